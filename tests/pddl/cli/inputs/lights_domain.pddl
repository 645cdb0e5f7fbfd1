; A room is lit when some switch wired to it is on (a derived predicate).
(define (domain lights)
  (:requirements :strips :typing :negative-preconditions :derived-predicates
                 :existential-preconditions :universal-preconditions)
  (:types room switch)
  (:predicates (wired ?s - switch ?r - room) (on ?s - switch) (lit ?r - room))
  (:derived (lit ?r - room)
    (exists (?s - switch) (and (wired ?s ?r) (on ?s))))
  (:action flip
    :parameters (?s - switch)
    :precondition (not (on ?s))
    :effect (on ?s)))
