; expect: E0802 at 5:18
(define (domain d) (:requirements :adl)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x)
    :effect (not (exists (?y) (q ?y)))))
