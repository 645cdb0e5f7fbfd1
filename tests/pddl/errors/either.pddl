; expect: E0802 at 4:25
(define (domain d) (:requirements :strips :typing)
  (:types truck plane place)
  (:predicates (at ?x - (either truck plane) ?p - place)))
