; café au lait
(define (domain d) (:requirements :strips)
  (:predicates (p)))
