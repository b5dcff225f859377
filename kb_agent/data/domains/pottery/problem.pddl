; 12x12 map with a wall border: a clay pit, 3 trees, a wheel, a kiln, 2 feldspar rocks, the
; agent, 91 free cells.
(define (problem make_a_glazed_pot)
  (:domain pottery)
  (:init
    (facing air) (holding air)
    (= (world air) 91) (= (world wall) 44) (= (world clay_pit) 1) (= (world tree) 3)
    (= (world wheel) 1) (= (world kiln) 1) (= (world feldspar) 2)
    (= (world clay) 0) (= (world wood) 0) (= (world pot) 0) (= (world fired_pot) 0)
    (= (world glaze) 0) (= (world glazed_pot) 0)
    (= (inventory air) 0) (= (inventory wall) 0) (= (inventory clay_pit) 0)
    (= (inventory tree) 0) (= (inventory wheel) 0) (= (inventory kiln) 0)
    (= (inventory feldspar) 0) (= (inventory clay) 0) (= (inventory wood) 0)
    (= (inventory pot) 0) (= (inventory fired_pot) 0) (= (inventory glaze) 0)
    (= (inventory glazed_pot) 0))
  (:goal (>= (inventory glazed_pot) 1)))
