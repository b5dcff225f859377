; Crafting a pogo stick in a walled gridworld (after NovelGridworlds).
; World counts and inventory counts are numeric fluents; `facing` is what is in
; front of the agent, `holding` the selected item.
(define (domain pogostick)
  (:requirements :typing :negative-preconditions :numeric-fluents)
  (:types physobj)
  (:constants
    air wall tree crafting_table
    tree_log plank stick tree_tap rubber pogo_stick - physobj)
  (:predicates
    (facing ?x - physobj)
    (holding ?x - physobj))
  (:functions
    (world ?x - physobj)
    (inventory ?x - physobj))

  (:action approach
    :parameters (?from - physobj ?to - physobj)
    :precondition (and (facing ?from) (>= (world ?to) 1) (not (facing ?to)))
    :effect (and (not (facing ?from)) (facing ?to)))

  (:action break
    :parameters ()
    :precondition (and (facing tree) (>= (world tree) 1))
    :effect (and (not (facing tree)) (facing air)
                 (decrease (world tree) 1) (increase (world air) 1)
                 (increase (inventory tree_log) 1)))

  (:action craft_plank
    :parameters ()
    :precondition (>= (inventory tree_log) 1)
    :effect (and (decrease (inventory tree_log) 1) (increase (inventory plank) 4)))

  (:action craft_stick
    :parameters ()
    :precondition (>= (inventory plank) 2)
    :effect (and (decrease (inventory plank) 2) (increase (inventory stick) 4)))

  (:action craft_tree_tap
    :parameters ()
    :precondition (and (facing crafting_table)
                       (>= (inventory plank) 4) (>= (inventory stick) 1))
    :effect (and (decrease (inventory plank) 4) (decrease (inventory stick) 1)
                 (increase (inventory tree_tap) 1)))

  (:action select
    :parameters (?from - physobj ?item - physobj)
    :precondition (and (holding ?from) (>= (inventory ?item) 1) (not (holding ?item)))
    :effect (and (not (holding ?from)) (holding ?item)))

  (:action extract_rubber
    :parameters ()
    :precondition (and (holding tree_tap) (facing tree) (>= (world tree) 1))
    :effect (increase (inventory rubber) 1))

  (:action craft_pogo_stick
    :parameters ()
    :precondition (and (facing crafting_table)
                       (>= (inventory stick) 4) (>= (inventory plank) 2)
                       (>= (inventory rubber) 1))
    :effect (and (decrease (inventory stick) 4) (decrease (inventory plank) 2)
                 (decrease (inventory rubber) 1) (increase (inventory pogo_stick) 1)))
)
