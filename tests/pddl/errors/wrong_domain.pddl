; expect: W0802 at 3:30
; domain: bw.pddl
(define (problem p) (:domain blocksworld)
  (:objects a - block)
  (:init (clear a) (handempty))
  (:goal (holding a)))
