; expect: E0806 at 3:2
; domain: bw.pddl
(define (problem p) (:domain bw)
  (:objects a - block)
  (:init (clear a)))
