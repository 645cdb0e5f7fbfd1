; expect: E0811 at 6:13
(define (domain d) (:requirements :strips :derived-predicates)
  (:predicates (p ?x) (q ?x))
  (:derived (q ?x) (p ?x))
  (:action a :parameters (?x)
    :effect (q ?x)))
