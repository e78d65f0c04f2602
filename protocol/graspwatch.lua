-- graspwatch.lua: Wireshark (>= 4.0) dissector for graspwatch's CAN frames (issue #4), a third
-- reading of protocol/graspwatch.dbc next to the C++ codecs and firmware_link/:
--   0x040 GW_EVENT, 0x041 GW_STATUS, 0x400 GW_MEASUREMENT  (E2E: AUTOSAR E2E Profile 1)
--   0x048 GW_JOINTS, 0x04C GW_ARM_POSE_POSITION, 0x04D GW_ARM_POSE_ORIENTATION
-- Fields are named graspwatch.<MESSAGE>.<Signal> after the DBC (e.g. graspwatch.GW_EVENT.EventKind),
-- in the DBC's physical units; raw values as graspwatch.<MESSAGE>.<Signal>.raw where scaled.
-- E2E frames get graspwatch.e2e.crc_status (1 good, 0 bad), graspwatch.e2e.crc_expected and,
-- on a mismatch, the expert info graspwatch.e2e.crc_bad (checksum error). A counter that
-- repeats the previous frame's (same message, in capture order) is flagged graspwatch.e2e.repeated;
-- counter 15 (not a Profile 1 value, which runs 0..14) gets graspwatch.e2e.counter_invalid.
--
-- Use: tshark -X lua_script:protocol/graspwatch.lua -r capture.log   (candump -l logs are read
-- directly, as are SocketCAN pcaps); or copy it to ~/.local/lib/wireshark/plugins/.
-- The ids are the default plan (protocol/can_id_plan.h); a deployment that remaps them sets the
-- preferences graspwatch.id_event etc. (Edit > Preferences > Protocols > GRASPWATCH, or
-- tshark -o graspwatch.id_event:0x050).
-- Registered on the SocketCAN dissector table "can.id" (standard 11-bit ids).

local gw = Proto("graspwatch", "graspwatch CAN (GRASPWATCH)")

local DATA_ID = { GW_EVENT = 0x4701, GW_STATUS = 0x4702, GW_MEASUREMENT = 0x4703 }

local KIND = { [1] = "deformed", [2] = "contact_lost", [3] = "object_fell", [4] = "tracking_lost", [5] = "calibration_drift" }
local STATE = { [0] = "starting", [1] = "idle", [2] = "supervising", [3] = "maintenance", [4] = "fault" }
local FSM = { [0] = "undeformed", [1] = "on_hold", [2] = "deformed" }

-- Signal tables, as in the DBC: name, start bit, width, signed, factor, unit, value strings.
local MESSAGES = {
  GW_EVENT = {
    { "EventCrc", 0, 8 }, { "EventCounter", 8, 4 }, { "EventKind", 12, 4, false, nil, nil, KIND },
    { "EventDeformationLevel", 16, 12, false, 0.00025 }, { "EventIntersectionLevel", 28, 12, false, 0.00025 },
    { "EventFrameIndex", 40, 24 },
  },
  GW_STATUS = {
    { "StatusCrc", 0, 8 }, { "StatusCounter", 8, 4 }, { "StatusState", 12, 4, false, nil, nil, STATE },
    { "StatusFps", 16, 16, false, 0.01, "1/s" }, { "StatusErrSensorStalled", 32, 1 }, { "StatusErrJointsStale", 33, 1 },
    { "StatusErrCan", 34, 1 }, { "StatusErrOverload", 35, 1 },
    { "StatusErrCalibrationDrift", 36, 1 }, { "StatusReserved", 37, 3 }, { "StatusUptime", 40, 24, false, nil, "s" },
  },
  GW_JOINTS = {
    { "JointsSampleCounter", 0, 8 }, { "JointsFrameIndex", 8, 4 }, { "JointsLastFrameIndex", 12, 4 },
    { "JointsSlot0", 16, 16, true, 0.0001, "rad" }, { "JointsSlot1", 32, 16, true, 0.0001, "rad" },
    { "JointsSlot2", 48, 16, true, 0.0001, "rad" },
  },
  GW_ARM_POSE_POSITION = {
    { "ArmPosCounter", 0, 8 }, { "ArmPosX", 8, 16, true, 0.0001, "m" }, { "ArmPosY", 24, 16, true, 0.0001, "m" },
    { "ArmPosZ", 40, 16, true, 0.0001, "m" }, { "ArmPosReserved", 56, 8 },
  },
  GW_ARM_POSE_ORIENTATION = {
    { "ArmOriCounter", 0, 8 }, { "ArmOriQw", 8, 14, true, 1 / 8191 }, { "ArmOriQx", 22, 14, true, 1 / 8191 },
    { "ArmOriQy", 36, 14, true, 1 / 8191 }, { "ArmOriQz", 50, 14, true, 1 / 8191 },
  },
  GW_MEASUREMENT = {
    { "MeasCrc", 0, 8 }, { "MeasCounter", 8, 4 }, { "MeasFsmState", 12, 2, false, nil, nil, FSM },
    { "MeasDeformationLevel", 14, 8, false, 0.004 }, { "MeasHandVolume", 22, 14, false, 0.25, "cm3" },
    { "MeasObjectVolume", 36, 14, false, 0.25, "cm3" }, { "MeasIntersectionVolume", 50, 14, false, 0.25, "cm3" },
  },
}
local ORDER = { "GW_EVENT", "GW_STATUS", "GW_JOINTS", "GW_ARM_POSE_POSITION", "GW_ARM_POSE_ORIENTATION",
                "GW_MEASUREMENT" }

local fields = {}
local pf = {}  -- pf[message][signal] = { value = ProtoField, raw = ProtoField or nil }
for _, msg in ipairs(ORDER) do
  pf[msg] = {}
  for _, s in ipairs(MESSAGES[msg]) do
    local name, _, width, signed, factor, unit, vs = table.unpack(s)
    local abbr = "graspwatch." .. msg .. "." .. name
    local entry = {}
    if factor then
      entry.value = ProtoField.double(abbr, name .. (unit and (" [" .. unit .. "]") or ""))
      entry.raw = (signed and ProtoField.int32 or ProtoField.uint32)(abbr .. ".raw", name .. " (raw)", base.DEC)
      table.insert(fields, entry.raw)
    elseif name:sub(-3) == "Crc" then
      entry.value = ProtoField.uint8(abbr, name, base.HEX)
    else
      entry.value = ProtoField.uint32(abbr, name, base.DEC, vs)
    end
    table.insert(fields, entry.value)
    pf[msg][name] = entry
  end
end
local f_message = ProtoField.string("graspwatch.message", "Message")
local f_crc_status = ProtoField.uint8("graspwatch.e2e.crc_status", "CRC status", base.DEC, { [0] = "Bad", [1] = "Good" })
local f_crc_expected = ProtoField.uint8("graspwatch.e2e.crc_expected", "CRC expected", base.HEX)
local f_repeated = ProtoField.bool("graspwatch.e2e.repeated", "Counter repeated")
local f_counter_invalid = ProtoField.bool("graspwatch.e2e.counter_invalid", "Counter 15 (invalid in Profile 1)")
table.insert(fields, f_message)
table.insert(fields, f_crc_status)
table.insert(fields, f_crc_expected)
table.insert(fields, f_repeated)
table.insert(fields, f_counter_invalid)
gw.fields = fields

local ex_crc = ProtoExpert.new("graspwatch.e2e.crc_bad", "E2E CRC mismatch (corrupted or misrouted frame)",
                               expert.group.CHECKSUM, expert.severity.ERROR)
local ex_repeated = ProtoExpert.new("graspwatch.e2e.repeated_counter", "E2E counter repeated (stuck sender)",
                                    expert.group.SEQUENCE, expert.severity.WARN)
local ex_counter = ProtoExpert.new("graspwatch.e2e.counter_invalid", "E2E counter 15 (Profile 1 counts 0..14)",
                                   expert.group.PROTOCOL, expert.severity.ERROR)
local ex_len = ProtoExpert.new("graspwatch.bad_length", "graspwatch frames carry 8 bytes",
                               expert.group.MALFORMED, expert.severity.ERROR)
local ex_range = ProtoExpert.new("graspwatch.out_of_range", "Signal outside its DBC range",
                                 expert.group.PROTOCOL, expert.severity.WARN)
gw.experts = { ex_crc, ex_repeated, ex_counter, ex_len, ex_range }

-- Preferences: the deployment's CAN ids (default plan).
local DEFAULT_IDS = { GW_EVENT = 0x040, GW_STATUS = 0x041, GW_JOINTS = 0x048, GW_ARM_POSE_POSITION = 0x04C,
                      GW_ARM_POSE_ORIENTATION = 0x04D, GW_MEASUREMENT = 0x400 }
local PREF_NAME = { GW_EVENT = "id_event", GW_STATUS = "id_status", GW_JOINTS = "id_joints",
                    GW_ARM_POSE_POSITION = "id_arm_pose_position",
                    GW_ARM_POSE_ORIENTATION = "id_arm_pose_orientation", GW_MEASUREMENT = "id_measurement" }
for _, msg in ipairs(ORDER) do
  gw.prefs[PREF_NAME[msg]] = Pref.uint(msg .. " CAN id", DEFAULT_IDS[msg], "11-bit CAN id of " .. msg)
end

-- AUTOSAR E2E Profile 1 (DataIDMode BOTH): Crc_CalculateCRC8 chained from start 0xFF, the
-- result XORed with 0xFF, which is CRC-8 poly 0x1D, init 0x00, no final xor, not reflected.
local function crc8(bytes)
  local crc = 0x00
  for _, b in ipairs(bytes) do
    crc = bit32.bxor(crc, b)
    for _ = 1, 8 do
      if bit32.band(crc, 0x80) ~= 0 then
        crc = bit32.band(bit32.bxor(bit32.lshift(crc, 1), 0x1D), 0xFF)
      else
        crc = bit32.band(bit32.lshift(crc, 1), 0xFF)
      end
    end
  end
  return crc
end

-- Bits start .. start+width-1 of the little-endian 8 data bytes (DBC "@1" numbering).
local function get_bits(bytes, start, width, signed)
  local v = 0
  for k = width - 1, 0, -1 do
    local bitno = start + k
    local byte = bytes[math.floor(bitno / 8) + 1]
    v = v * 2 + bit32.band(bit32.rshift(byte, bitno % 8), 1)
  end
  if signed and v >= 2 ^ (width - 1) then v = v - 2 ^ width end
  return v
end

local by_id = {}
local last_counter = {}  -- message -> { [frame number] = previous frame's counter }, capture order
local prev_counter = {}  -- message -> counter of the last frame seen in the first pass

local function dissect(msg, tvb, pinfo, tree)
  pinfo.cols.protocol = "GRASPWATCH"
  local subtree = tree:add(gw, tvb(), "graspwatch " .. msg)
  subtree:add(f_message, msg)
  if tvb:len() ~= 8 then
    subtree:add_proto_expert_info(ex_len)
    return tvb:len()
  end
  local bytes = {}
  for i = 0, 7 do bytes[i + 1] = tvb(i, 1):uint() end
  local info = { msg }
  for _, s in ipairs(MESSAGES[msg]) do
    local name, start, width, signed, factor, _, vs = table.unpack(s)
    local raw = get_bits(bytes, start, width, signed)
    local lo = math.floor(start / 8)
    local range = tvb(lo, math.floor((start + width - 1) / 8) - lo + 1)
    local entry = pf[msg][name]
    if msg == "GW_JOINTS" and factor and raw == -32768 then
      subtree:add(range, name .. ": no joint (raw -32768)")
      entry = nil
    elseif (msg == "GW_MEASUREMENT") and (name == "MeasObjectVolume" or name == "MeasIntersectionVolume") and raw == 16383 then
      local item = subtree:add(entry.value, range, raw * factor)
      item:append_text(" (not_available)")
      subtree:add(entry.raw, range, raw)
      entry = nil
    end
    if entry then
      if factor then
        subtree:add(entry.value, range, raw * factor)
        subtree:add(entry.raw, range, raw)
        table.insert(info, string.format("%s=%.6g", name, raw * factor))
      else
        local item = subtree:add(entry.value, range, raw)
        if vs and vs[raw] == nil then item:add_proto_expert_info(ex_range) end
        if name:sub(-3) ~= "Crc" then table.insert(info, name .. "=" .. (vs and vs[raw] or tostring(raw))) end
      end
    end
  end
  local data_id = DATA_ID[msg]
  if data_id then
    local expected = crc8({ data_id % 256, math.floor(data_id / 256), table.unpack(bytes, 2, 8) })
    subtree:add(f_crc_expected, tvb(0, 1), expected)
    local ok = expected == bytes[1]
    local item = subtree:add(f_crc_status, tvb(0, 1), ok and 1 or 0)
    if not ok then
      item:add_proto_expert_info(ex_crc)
      table.insert(info, "[CRC BAD]")
    end
    -- Counter 15 is not a Profile 1 value: flagged, and (as a receiver does) not remembered.
    local counter = bytes[2] % 16
    if ok then
      local bad = subtree:add(f_counter_invalid, counter == 15)
      if counter == 15 then
        bad:add_proto_expert_info(ex_counter)
        table.insert(info, "[COUNTER INVALID]")
        ok = false
      end
    end
    -- Repeated counter, judged in capture order (first pass) and remembered per frame.
    last_counter[msg] = last_counter[msg] or {}
    if not pinfo.visited and ok then
      last_counter[msg][pinfo.number] = prev_counter[msg] or -1
      prev_counter[msg] = counter
    end
    local before = last_counter[msg][pinfo.number]
    if ok and before ~= nil then
      local rep = subtree:add(f_repeated, before == counter)
      if before == counter then
        rep:add_proto_expert_info(ex_repeated)
        table.insert(info, "[COUNTER REPEATED]")
      end
    end
  end
  pinfo.cols.info = table.concat(info, " ")
  return 8
end

local can_table = DissectorTable.get("can.id")
local registered = {}

local function register_ids()
  for id, _ in pairs(registered) do can_table:remove(id, gw) end
  registered = {}
  by_id = {}
  for _, msg in ipairs(ORDER) do
    local id = gw.prefs[PREF_NAME[msg]]
    by_id[id] = msg
    can_table:add(id, gw)
    registered[id] = true
  end
end

function gw.dissector(tvb, pinfo, tree)
  local msg = by_id[pinfo.match_uint]
  if msg == nil then return 0 end
  return dissect(msg, tvb, pinfo, tree)
end

function gw.prefs_changed() register_ids() end

function gw.init()
  last_counter = {}
  prev_counter = {}
end

register_ids()
