# kinematics: filled by its module
