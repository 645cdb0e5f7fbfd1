; expect: E0802 at 5:13
(define (domain d) (:requirements :adl)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x)
    :effect (exists (?y) (q ?y))))
