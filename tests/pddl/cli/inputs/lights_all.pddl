(define (problem all-lit) (:domain lights)
  (:objects hall attic - room s1 s2 s3 - switch)
  (:init (wired s1 hall) (wired s2 attic))
  (:goal (forall (?r - room) (lit ?r))))
