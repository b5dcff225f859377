; Crafting a pogo stick in a walled gridworld with a trader (after NovelGym's Polycraft
; pogo-stick task): logs from trees, planks and sticks from logs, rubber bought from the
; trader for planks, the pogo stick at the crafting table. A felled tree leaves a sapling;
; planting it on the free cell in front grows a new tree there.
; World counts and inventory counts are numeric fluents; `facing` is what is in front of
; the agent, `holding` the selected item.
(define (domain trading)
  (:requirements :typing :negative-preconditions :numeric-fluents)
  (:types physobj)
  (:constants
    air wall tree crafting_table trader
    tree_log sapling plank stick rubber pogo_stick - physobj)
  (:predicates
    (facing ?x - physobj)
    (holding ?x - physobj))
  (:functions
    (world ?x - physobj)
    (inventory ?x - physobj))

  ; one env step: walk to a free cell beside the nearest ?to and face it
  (:action approach
    :parameters (?from - physobj ?to - physobj)
    :precondition (and (facing ?from) (>= (world ?to) 1) (not (facing ?to)))
    :effect (and (not (facing ?from)) (facing ?to)))

  ; fell the tree in front: a log and a sapling, free space where it stood
  (:action break
    :parameters ()
    :precondition (and (facing tree) (>= (world tree) 1))
    :effect (and (not (facing tree)) (facing air)
                 (decrease (world tree) 1) (increase (world air) 1)
                 (increase (inventory tree_log) 1) (increase (inventory sapling) 1)))

  ; plant a sapling on the free cell in front: a tree grows there
  (:action place_sapling
    :parameters ()
    :precondition (and (facing air) (>= (inventory sapling) 1))
    :effect (and (not (facing air)) (facing tree)
                 (decrease (inventory sapling) 1)
                 (increase (world tree) 1) (decrease (world air) 1)))

  (:action craft_plank
    :parameters ()
    :precondition (>= (inventory tree_log) 1)
    :effect (and (decrease (inventory tree_log) 1) (increase (inventory plank) 4)))

  (:action craft_stick
    :parameters ()
    :precondition (>= (inventory plank) 2)
    :effect (and (decrease (inventory plank) 2) (increase (inventory stick) 4)))

  ; the trader in front takes 2 planks for 1 rubber
  (:action trade
    :parameters ()
    :precondition (and (facing trader) (>= (inventory plank) 2))
    :effect (and (decrease (inventory plank) 2) (increase (inventory rubber) 1)))

  (:action select
    :parameters (?from - physobj ?item - physobj)
    :precondition (and (holding ?from) (>= (inventory ?item) 1) (not (holding ?item)))
    :effect (and (not (holding ?from)) (holding ?item)))

  (:action craft_pogo_stick
    :parameters ()
    :precondition (and (facing crafting_table)
                       (>= (inventory stick) 4) (>= (inventory plank) 2)
                       (>= (inventory rubber) 1))
    :effect (and (decrease (inventory stick) 4) (decrease (inventory plank) 2)
                 (decrease (inventory rubber) 1) (increase (inventory pogo_stick) 1)))
)
