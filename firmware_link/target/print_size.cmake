# cmake -DSIZE=<arm-none-eabi-size> -DELF=<image> -P print_size.cmake
# Prints size(1)'s Berkeley line and one summary line: flash = text + data (the .data image is
# stored in flash), RAM = data + bss (the stack is the caller's, see the .su files).
execute_process(COMMAND ${SIZE} ${ELF} OUTPUT_VARIABLE berkeley COMMAND_ERROR_IS_FATAL ANY)
message("${berkeley}")
string(REGEX MATCH "\n[ \t]*([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" row "${berkeley}")
set(text ${CMAKE_MATCH_1})
set(data ${CMAKE_MATCH_2})
set(bss ${CMAKE_MATCH_3})
math(EXPR flash "${text} + ${data}")
math(EXPR ram "${data} + ${bss}")
get_filename_component(name ${ELF} NAME)
message("gwlink firmware size (${name}): flash ${flash} B (text ${text} + data ${data}), RAM ${ram} B (data ${data} + bss ${bss})")
