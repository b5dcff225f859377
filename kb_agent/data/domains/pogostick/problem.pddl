; 12x12 map with a wall border: 5 trees, 1 crafting table, the agent, 93 free cells.
(define (problem craft_pogo_stick)
  (:domain pogostick)
  (:init
    (facing air) (holding air)
    (= (world air) 93) (= (world wall) 44) (= (world tree) 5) (= (world crafting_table) 1)
    (= (world tree_log) 0) (= (world plank) 0) (= (world stick) 0) (= (world tree_tap) 0)
    (= (world rubber) 0) (= (world pogo_stick) 0)
    (= (inventory air) 0) (= (inventory wall) 0) (= (inventory tree) 0)
    (= (inventory crafting_table) 0) (= (inventory tree_log) 0) (= (inventory plank) 0)
    (= (inventory stick) 0) (= (inventory tree_tap) 0) (= (inventory rubber) 0)
    (= (inventory pogo_stick) 0))
  (:goal (>= (inventory pogo_stick) 1)))
