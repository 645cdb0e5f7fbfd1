; expect: E0805 at 3:29
(define (domain d) (:requirements :strips)
  (:predicates (on-top ?x) (on_top ?x)))
