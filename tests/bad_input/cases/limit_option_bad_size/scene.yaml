objects: [table, red_apple, green_apple, cutting_board, plate]
supports: [table]
relations: ["red_apple on cutting_board", "green_apple on cutting_board", "cutting_board on table", "plate on table"]
goal: put_on_top(cutting_board, plate)
