# An obstacle in the map's layout (NovelGym's multi_rooms): a wall splits the map into two
# rooms joined by one doorway, and a closed door stands in it; break facing the door opens
# it (the door becomes free space). Where the plan needs a tree, the crafting table or the
# trader from the other room, it fails at that `approach` (no path).
name: two_rooms
description: The map is two rooms joined by one doorway with a closed door; break opens it.
world: trading
entities:
  door: {glyph: "D", color: [150, 90, 40]}
rooms: {count: 2, door: door}
rules:
  add:
    - name: open_door
      action: break
      when: {facing: door}
      do: {faced: air}
ground_truth:
  new_entities: [door]
  added_rules: [open_door]
  expected_failure: approach
  failure_kind: precondition
  solution: [approach door, break]
  notes: >-
    The dividing wall adds to the wall count and the door is new in the world counts.
    approach finds no path to what lies behind the closed door only; once break opens it,
    the failed approach (and every later one) finds its path. Where everything the plan
    needs is in the agent's room, nothing fails.
