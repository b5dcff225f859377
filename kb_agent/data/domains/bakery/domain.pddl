; Baking bread in a walled gridworld: harvest wheat, grind it at the mill, draw water at
; the well, knead dough, bake it in the oven. World and inventory counts are numeric
; fluents; `facing` is what is in front of the agent.
(define (domain bakery)
  (:requirements :typing :negative-preconditions :numeric-fluents)
  (:types physobj)
  (:constants
    air wall wheat mill well oven
    grain flour water dough bread - physobj)
  (:predicates
    (facing ?x - physobj))
  (:functions
    (world ?x - physobj)
    (inventory ?x - physobj))

  (:action approach
    :parameters (?from - physobj ?to - physobj)
    :precondition (and (facing ?from) (>= (world ?to) 1) (not (facing ?to)))
    :effect (and (not (facing ?from)) (facing ?to)))

  (:action harvest
    :parameters ()
    :precondition (and (facing wheat) (>= (world wheat) 1))
    :effect (and (not (facing wheat)) (facing air)
                 (decrease (world wheat) 1) (increase (world air) 1)
                 (increase (inventory grain) 2)))

  (:action grind
    :parameters ()
    :precondition (and (facing mill) (>= (inventory grain) 2))
    :effect (and (decrease (inventory grain) 2) (increase (inventory flour) 1)))

  (:action draw_water
    :parameters ()
    :precondition (and (facing well) (< (inventory water) 2))
    :effect (increase (inventory water) 1))

  (:action knead
    :parameters ()
    :precondition (and (>= (inventory flour) 2) (>= (inventory water) 1))
    :effect (and (decrease (inventory flour) 2) (decrease (inventory water) 1)
                 (increase (inventory dough) 1)))

  (:action bake
    :parameters ()
    :precondition (and (facing oven) (>= (inventory dough) 1))
    :effect (and (decrease (inventory dough) 1) (increase (inventory bread) 1)))
)
