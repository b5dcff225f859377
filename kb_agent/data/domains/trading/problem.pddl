; 12x12 map with a wall border: 4 trees, 1 crafting table, 1 trader, the agent, 93 free cells.
(define (problem trade_for_a_pogo_stick)
  (:domain trading)
  (:init
    (facing air) (holding air)
    (= (world air) 93) (= (world wall) 44) (= (world tree) 4) (= (world crafting_table) 1)
    (= (world trader) 1)
    (= (world tree_log) 0) (= (world sapling) 0) (= (world plank) 0) (= (world stick) 0)
    (= (world rubber) 0) (= (world pogo_stick) 0)
    (= (inventory air) 0) (= (inventory wall) 0) (= (inventory tree) 0)
    (= (inventory crafting_table) 0) (= (inventory trader) 0) (= (inventory tree_log) 0)
    (= (inventory sapling) 0) (= (inventory plank) 0) (= (inventory stick) 0)
    (= (inventory rubber) 0) (= (inventory pogo_stick) 0))
  (:goal (>= (inventory pogo_stick) 1)))
