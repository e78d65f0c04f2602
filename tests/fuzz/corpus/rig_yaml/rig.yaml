base_link: hand_base
fingertip_links: [thumb_tip, index_tip, middle_tip, ring_tip]
palm_link: palm
# camera <- hand base, row-major 4x4 (metres)
camera_T_base: [0, -1, 0, 0.1,
                1, 0, 0, -0.2,
                0, 0, 1, 0.65,
                0, 0, 0, 1]
