//! Where the cube goes after a success (`Places`): the tube's four places
//! as `domains/tube_pull` gives them (left/right × back/front).

use faber_learn::run::{Places, next_place};

/// left_back, left_front, right_back, right_front.
const CENTRES: [(f64, f64); 4] = [(-0.05, 0.725), (-0.05, 0.575), (0.05, 0.725), (0.05, 0.575)];

#[test]
fn cover_goes_first_where_one_thing_differs_from_the_positives() {
    // The demonstration at right_back: left_back differs in its side only
    // (0.10 m away), right_front in its end only (0.15 m), left_front in
    // both. The nearest unseen place is left_back, whatever the draw.
    let seen = [false, false, true, false];
    for draw in 0..20 {
        assert_eq!(next_place(Places::Cover, 2, &CENTRES, &seen, draw), 0);
    }
}

#[test]
fn cover_draws_among_equally_near_unseen_places_and_never_repeats_one() {
    // Positives at right_back and left_back: left_front and right_front
    // are both 0.15 m from one of them.
    let seen = [true, false, true, false];
    let got: std::collections::BTreeSet<usize> = (0..20)
        .map(|draw| next_place(Places::Cover, 0, &CENTRES, &seen, draw))
        .collect();
    assert_eq!(got, [1, 3].into_iter().collect());
    // Three seen: the fourth, from anywhere.
    let seen = [true, true, true, false];
    for (from, draw) in [(0, 0), (1, 7), (2, 3)] {
        assert_eq!(next_place(Places::Cover, from, &CENTRES, &seen, draw), 3);
    }
}

#[test]
fn once_every_place_has_a_positive_cover_moves_as_random_does() {
    let seen = [true; 4];
    for from in 0..4 {
        for draw in 0..3 {
            let a = next_place(Places::Cover, from, &CENTRES, &seen, draw);
            let b = next_place(Places::Random, from, &CENTRES, &seen, draw);
            assert_eq!(a, b);
            assert_ne!(a, from, "the cube moves");
        }
    }
}

#[test]
fn random_takes_each_other_place_for_some_draw_and_stays_with_one_place() {
    let seen = [false; 4];
    let got: std::collections::BTreeSet<usize> = (0..3)
        .map(|draw| next_place(Places::Random, 1, &CENTRES, &seen, draw))
        .collect();
    assert_eq!(got, [0, 2, 3].into_iter().collect());
    assert_eq!(next_place(Places::Cover, 0, &CENTRES[..1], &[true], 5), 0);
}
