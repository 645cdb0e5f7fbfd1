; expect: E0803 at 4:14
(define (domain d) (:requirements :strips :derived-predicates)
  (:predicates (p ?x))
  (:derived (r ?x) (p ?x))
  (:action a :parameters (?x)
    :effect (p ?x)))
