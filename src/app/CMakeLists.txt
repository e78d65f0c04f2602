# app: filled by its module
