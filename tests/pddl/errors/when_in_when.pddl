; expect: E0802 at 5:39
(define (domain d) (:requirements :adl)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters ()
    :effect (forall (?y) (when (p ?y) (when (q ?y) (p ?y))))))
