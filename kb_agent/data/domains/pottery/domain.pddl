; Making a glazed pot in a walled gridworld: dig clay at the clay pit (at most 3 lumps
; carried), throw a pot on the wheel, fell a tree for wood, fire the pot in the kiln with
; the wood held to feed it, grind glaze from feldspar, dip the fired pot in it.
; World counts and inventory counts are numeric fluents; `facing` is what is in front of
; the agent, `holding` the selected item.
(define (domain pottery)
  (:requirements :typing :negative-preconditions :numeric-fluents)
  (:types physobj)
  (:constants
    air wall clay_pit tree wheel kiln feldspar
    clay wood pot fired_pot glaze glazed_pot - physobj)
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

  ; a lump of clay from the pit in front (the pit stays); at most 3 lumps carried
  (:action dig
    :parameters ()
    :precondition (and (facing clay_pit) (< (inventory clay) 3))
    :effect (increase (inventory clay) 1))

  ; fell the tree in front: 2 wood, free space where it stood
  (:action chop
    :parameters ()
    :precondition (and (facing tree) (>= (world tree) 1))
    :effect (and (not (facing tree)) (facing air)
                 (decrease (world tree) 1) (increase (world air) 1)
                 (increase (inventory wood) 2)))

  (:action shape
    :parameters ()
    :precondition (and (facing wheel) (>= (inventory clay) 2))
    :effect (and (decrease (inventory clay) 2) (increase (inventory pot) 1)))

  (:action select
    :parameters (?from - physobj ?item - physobj)
    :precondition (and (holding ?from) (>= (inventory ?item) 1) (not (holding ?item)))
    :effect (and (not (holding ?from)) (holding ?item)))

  ; the kiln in front, fed with the wood held: one piece of wood burnt per pot fired
  (:action fire
    :parameters ()
    :precondition (and (facing kiln) (holding wood)
                       (>= (inventory wood) 1) (>= (inventory pot) 1))
    :effect (and (decrease (inventory wood) 1) (decrease (inventory pot) 1)
                 (increase (inventory fired_pot) 1)))

  ; glaze from the feldspar in front (it stays)
  (:action grind
    :parameters ()
    :precondition (facing feldspar)
    :effect (increase (inventory glaze) 1))

  (:action dip
    :parameters ()
    :precondition (and (>= (inventory fired_pot) 1) (>= (inventory glaze) 1))
    :effect (and (decrease (inventory fired_pot) 1) (decrease (inventory glaze) 1)
                 (increase (inventory glazed_pot) 1)))
)
