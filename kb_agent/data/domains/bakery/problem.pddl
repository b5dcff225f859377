; 12x12 map with a wall border: 6 wheat, a mill, a well, an oven, the agent, 90 free cells.
(define (problem bake_bread)
  (:domain bakery)
  (:init
    (facing air)
    (= (world air) 90) (= (world wall) 44) (= (world wheat) 6) (= (world mill) 1)
    (= (world well) 1) (= (world oven) 1)
    (= (world grain) 0) (= (world flour) 0) (= (world water) 0) (= (world dough) 0)
    (= (world bread) 0)
    (= (inventory air) 0) (= (inventory wall) 0) (= (inventory wheat) 0)
    (= (inventory mill) 0) (= (inventory well) 0) (= (inventory oven) 0)
    (= (inventory grain) 0) (= (inventory flour) 0) (= (inventory water) 0)
    (= (inventory dough) 0) (= (inventory bread) 0))
  (:goal (>= (inventory bread) 1)))
