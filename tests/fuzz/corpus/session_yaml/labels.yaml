object: sponge
scenario: grasp
