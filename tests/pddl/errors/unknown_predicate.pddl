; expect: E0803 at 6:37
(define (domain bw) (:requirements :strips)
  (:predicates (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x)
    :precondition (and (clear ?x) (handempty))
    :effect (and (holding ?x) (not (cleared ?x)))))
