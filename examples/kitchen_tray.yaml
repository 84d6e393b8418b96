# yaml-language-server: $schema=../ontology/scene.schema.json
# A kitchen-sized scene (20 objects): three towers of three blocks on a tray, a free plate
# and eight cups, every second one touching the one before. Moving the tray onto the plate
# means clearing all nine blocks first: 10 actions (secplan.sec.generate.tray_towers(3, 3, 8)).
name: kitchen-tray
objects: [table, tray, plate, block0_0, block0_1, block0_2, block1_0, block1_1, block1_2, block2_0, block2_1, block2_2, cup0, cup1, cup2, cup3, cup4, cup5, cup6, cup7]
supports: [table]
relations:
  - "tray on table"
  - "plate on table"
  - "block0_0 on tray"
  - "block0_1 on block0_0"
  - "block0_2 on block0_1"
  - "block1_0 on tray"
  - "block1_1 on block1_0"
  - "block1_2 on block1_1"
  - "block2_0 on tray"
  - "block2_1 on block2_0"
  - "block2_2 on block2_1"
  - "cup0 on table"
  - "cup1 on table"
  - "cup1 beside cup0"
  - "cup2 on table"
  - "cup3 on table"
  - "cup3 beside cup2"
  - "cup4 on table"
  - "cup5 on table"
  - "cup5 beside cup4"
  - "cup6 on table"
  - "cup7 on table"
  - "cup7 beside cup6"
goal: put_on_top(tray, plate)
