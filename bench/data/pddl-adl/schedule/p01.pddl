(define (problem schedule-2)
(:domain schedule)
(:objects
    b0 a0 - part
    circular oblong - ashape
    blue yellow red black - colour
    two three one - width
    back front - anorient
)
(:init
    (shape a0 cylindrical)
    (surface-condition a0 smooth)
    (painted a0 blue)
    (has-hole a0 three back)
    (temperature a0 cold)
    (shape b0 circular)
    (surface-condition b0 rough)
    (painted b0 black)
    (has-hole b0 one front)
    (temperature b0 cold)
    (can-orient drill-press back)
    (can-orient punch back)
    (can-orient drill-press front)
    (can-orient punch front)
    (has-paint immersion-painter blue)
    (has-paint spray-painter blue)
    (has-paint immersion-painter yellow)
    (has-paint spray-painter yellow)
    (has-paint immersion-painter red)
    (has-paint spray-painter red)
    (has-paint immersion-painter black)
    (has-paint spray-painter black)
    (has-bit drill-press two)
    (has-bit punch two)
    (has-bit drill-press three)
    (has-bit punch three)
    (has-bit drill-press one)
    (has-bit punch one)
)
(:goal (and
    (painted a0 red)
    (surface-condition a0 polished)
)))
