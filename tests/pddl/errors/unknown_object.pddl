; expect: E0803 at 5:27
; domain: bw.pddl
(define (problem p) (:domain bw)
  (:objects a b - block)
  (:init (clear a) (clear c) (handempty))
  (:goal (holding a)))
