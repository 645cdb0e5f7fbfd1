; expect: E0801 at 2:1
(define (domain d) (:requirements :strips)
  (:predicates (p ?x))
