(define (problem lamp) (:domain deepnot) (:objects lamp)
  (:init (on lamp)) (:goal (lit lamp)))
