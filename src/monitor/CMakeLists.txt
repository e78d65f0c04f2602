# monitor: filled by its module
