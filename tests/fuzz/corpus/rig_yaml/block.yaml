base_link: "base link"
fingertip_links:
  - "1"
  - tip/b
palm_link: palm
camera_T_base:
  - 0.955336489125606
  - -0.29552020666134
  - 0
  - 0
  - 0.29552020666134
  - 0.955336489125606
  - 0
  - 0
  - 0
  - 0
  - 1
  - 0.5
  - 0
  - 0
  - 0
  - 1
