; expect: E0804 at 5:19
(define (domain d) (:requirements :strips)
  (:predicates (on ?x ?y) (clear ?x))
  (:action a :parameters (?x ?y)
    :precondition (on ?x)
    :effect (clear ?y)))
