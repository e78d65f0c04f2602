# geometry: filled by its module
