# perception: filled by its module
