; expect: E0803 at 5:34
(define (domain d) (:requirements :strips)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x)
    :precondition (and (p ?x) (q ?y))
    :effect (q ?x)))
