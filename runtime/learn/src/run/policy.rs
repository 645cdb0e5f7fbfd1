//! How a learning run chooses its experiments, labels its trials and moves
//! the cube: the [`Policy`] and the rules it selects ([`next_place`],
//! [`tally`], [`label_of`]). Each choice has one name, parsed once
//! ([`std::str::FromStr`]) for the command line and the study alike.

use faber_ir::ir::Label;
use serde::{Deserialize, Serialize};

/// How experiments are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Experiments {
    /// The hypothesis is carried over to the cube's new place
    /// ([`crate::experiment`]), one guess a trial; a guess that no tool
    /// fits is a trial with no tool that ends the run of successes, and the
    /// next trial takes the next guess (faber's default).
    Carry,
    /// Carried over too, but the guesses are tried in turn before the robot
    /// acts until one lets an offered tool be placed by the solver
    /// ([`crate::run::choose_tool`]), so that no trial is spent on a guess
    /// no offered tool can test; a trial whose tools fit no guess tested
    /// nothing and leaves the run of successes as it stands (it still
    /// counts as a trial).
    Fit,
    /// The tool and the pose from hs and hg as they stand (the paper's
    /// algorithm 1).
    Paper,
}

/// How a trial repeated with fresh noise is labelled from its success rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Labels {
    /// The majority's label: positive at 50 % or more, negative below.
    Majority,
    /// Positive at 50 % or more; negative only when every repeat failed; a
    /// rate between is no example (the action works sometimes, so a
    /// failure says more about the noise than about the hypothesis, and hg
    /// is not specialised on it). A trial run once is labelled as it ends.
    Clear,
}

/// Where the cube goes after a success (the experiment's situation: which
/// generalisation the next trial tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Places {
    /// Another place drawn with the trial's seed (the paper's).
    Random,
    /// A place where no positive has been seen yet, the nearest such to
    /// those where positives were seen (so that it differs from them in as
    /// little as it can: one generalisation tested at a time; ties drawn
    /// with the trial's seed); once every place has its positive, another
    /// drawn at random. A success where a positive was already seen can
    /// teach hs nothing new (its bottom clause holds the same constants),
    /// so this puts each trial where a success generalises.
    Cover,
}

/// A choice's name, its value and every name, for parsing and printing.
trait Named: Sized + Copy + PartialEq + 'static {
    /// What the choice is called (`experiments`).
    const WHAT: &'static str;
    /// Every value with its name.
    const ALL: &'static [(&'static str, Self)];
    /// The value's name.
    fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, v)| *v == self)
            .map_or("?", |(n, _)| n)
    }
    /// The value named `s`.
    fn parse(s: &str) -> Result<Self, String> {
        Self::ALL
            .iter()
            .find(|(n, _)| *n == s)
            .map(|(_, v)| *v)
            .ok_or_else(|| {
                let names: Vec<String> = Self::ALL.iter().map(|(n, _)| format!("`{n}`")).collect();
                format!("{} is {}, not `{s}`", Self::WHAT, names.join(" or "))
            })
    }
}

impl Named for Experiments {
    const WHAT: &'static str = "experiments";
    const ALL: &'static [(&'static str, Experiments)] = &[
        ("carry", Experiments::Carry),
        ("fit", Experiments::Fit),
        ("paper", Experiments::Paper),
    ];
}

impl Named for Labels {
    const WHAT: &'static str = "labels";
    const ALL: &'static [(&'static str, Labels)] =
        &[("clear", Labels::Clear), ("majority", Labels::Majority)];
}

impl Named for Places {
    const WHAT: &'static str = "places";
    const ALL: &'static [(&'static str, Places)] =
        &[("cover", Places::Cover), ("random", Places::Random)];
}

/// `FromStr` and `Display` by the names of [`Named`].
macro_rules! by_name {
    ($($t:ty),*) => {$(
        impl std::str::FromStr for $t {
            type Err = String;
            fn from_str(s: &str) -> Result<$t, String> {
                <$t as Named>::parse(s)
            }
        }
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(Named::name(*self))
            }
        }
    )*};
}
by_name!(Experiments, Labels, Places);

/// How the learner chooses its experiments, labels its trials and moves
/// the cube.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(from = "PolicyRecord")]
pub struct Policy {
    /// How experiments are chosen.
    pub experiments: Experiments,
    /// How a repeated trial is labelled.
    pub labels: Labels,
    /// Where the cube goes after a success.
    pub places: Places,
}

/// A policy as checkpoints have recorded it: today's `experiments`, or the
/// two switches of earlier checkpoints (`carry`, and `fit`, absent before
/// `fit` was), with `places` absent before it was (the places were then
/// drawn at random).
#[derive(Deserialize)]
struct PolicyRecord {
    experiments: Option<Experiments>,
    carry: Option<bool>,
    #[serde(default)]
    fit: bool,
    labels: Labels,
    #[serde(default = "Places::random")]
    places: Places,
}

impl From<PolicyRecord> for Policy {
    fn from(r: PolicyRecord) -> Policy {
        let experiments = match (r.experiments, r.carry, r.fit) {
            (Some(e), _, _) => e,
            (None, Some(false), _) => Experiments::Paper,
            (None, _, true) => Experiments::Fit,
            (None, _, false) => Experiments::Carry,
        };
        Policy {
            experiments,
            labels: r.labels,
            places: r.places,
        }
    }
}

impl std::fmt::Display for Policy {
    /// `experiments carry, labels clear, places cover`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "experiments {}, labels {}, places {}",
            self.experiments, self.labels, self.places
        )
    }
}

impl Default for Policy {
    fn default() -> Policy {
        Policy {
            experiments: Experiments::Carry,
            labels: Labels::Clear,
            places: Places::Cover,
        }
    }
}

impl Policy {
    /// The policy of a checkpoint written before policies were recorded:
    /// the default's experiments and labels, with the cube's places drawn
    /// at random (the only choice then).
    pub fn legacy() -> Policy {
        Policy {
            places: Places::Random,
            ..Policy::default()
        }
    }

    /// Whether the hypothesis is carried over to the cube's new place.
    pub fn carries(self) -> bool {
        self.experiments != Experiments::Paper
    }
}

impl Places {
    /// [`Places::Random`], for serde's default.
    pub fn random() -> Places {
        Places::Random
    }
}

/// The cube's next place after a success at `place`, under `places`:
/// `centres` are the places' centres, `seen` whether a positive has been
/// seen at each, `draw` a seeded number.
pub fn next_place(
    places: Places,
    place: usize,
    centres: &[(f64, f64)],
    seen: &[bool],
    draw: u64,
) -> usize {
    let k = centres.len();
    if k < 2 {
        return place;
    }
    let random = (place + 1 + (draw % (k as u64 - 1)) as usize) % k;
    if places == Places::Random {
        return random;
    }
    let near = |i: usize| {
        (0..k)
            .filter(|&j| seen[j] || j == place)
            .map(|j| (centres[i].0 - centres[j].0).hypot(centres[i].1 - centres[j].1))
            .fold(f64::INFINITY, f64::min)
    };
    let open: Vec<usize> = (0..k).filter(|&i| i != place && !seen[i]).collect();
    let Some(best) = open.iter().map(|&i| near(i)).min_by(f64::total_cmp) else {
        return random;
    };
    let ties: Vec<usize> = open
        .into_iter()
        .filter(|&i| near(i) <= best + 1e-9)
        .collect();
    ties[(draw % ties.len() as u64) as usize]
}

/// The run of successes and the failures since the cube last moved (the
/// pair given), after a trial labelled `label` in which a tool was run or
/// not (`ran`): a positive adds to the run and clears the failures; under
/// [`Experiments::Fit`] a trial in which no offered tool fits tested
/// nothing and leaves both as they are; anything else ends the run and
/// counts a failure (the next guess, see [`crate::experiment`]).
pub fn tally(
    policy: Policy,
    label: Option<Label>,
    ran: bool,
    (consecutive, failures): (u32, usize),
) -> (u32, usize) {
    if label == Some(Label::Positive) {
        (consecutive + 1, 0)
    } else if policy.experiments == Experiments::Fit && !ran {
        (consecutive, failures)
    } else {
        (0, failures + 1)
    }
}

/// The label of a trial whose `repeats` repeats succeeded at rate
/// `success`, under `labels`; `None` for no example.
pub fn label_of(success: f64, repeats: usize, labels: Labels) -> Option<Label> {
    if success >= 0.5 {
        Some(Label::Positive)
    } else if labels == Labels::Clear && repeats > 1 && success > 0.0 {
        None
    } else {
        Some(Label::Negative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn under_fit_a_trial_with_no_tool_leaves_the_run_of_successes() {
        let carry = Policy::default();
        let fit = Policy {
            experiments: Experiments::Fit,
            ..carry
        };
        let pos = Some(Label::Positive);
        let neg = Some(Label::Negative);
        for p in [carry, fit] {
            assert_eq!(tally(p, pos, true, (2, 1)), (3, 0), "{p}");
            assert_eq!(tally(p, neg, true, (2, 0)), (0, 1), "{p}");
            // A tool ran but made no example (a partial success): the run ends.
            assert_eq!(tally(p, None, true, (3, 0)), (0, 1), "{p}");
        }
        // No tool fits: under carry the run ends and the next guess is
        // taken; under fit every guess was tried and nothing was tested.
        assert_eq!(tally(carry, None, false, (3, 0)), (0, 1));
        assert_eq!(tally(fit, None, false, (3, 0)), (3, 0));
    }

    #[test]
    fn clear_labels_make_no_example_of_a_partial_failure() {
        // Five repeats: 2 of 5 is no example under `Clear`, a negative
        // under `Majority`; 0 of 5 is a negative and 3 of 5 a positive
        // under both; a single run is labelled as it ends.
        assert_eq!(label_of(0.4, 5, Labels::Clear), None);
        assert_eq!(label_of(0.4, 5, Labels::Majority), Some(Label::Negative));
        assert_eq!(label_of(0.0, 5, Labels::Clear), Some(Label::Negative));
        assert_eq!(label_of(0.6, 5, Labels::Clear), Some(Label::Positive));
        assert_eq!(label_of(0.6, 5, Labels::Majority), Some(Label::Positive));
        assert_eq!(label_of(0.0, 1, Labels::Clear), Some(Label::Negative));
        assert_eq!(label_of(1.0, 1, Labels::Clear), Some(Label::Positive));
    }

    #[test]
    fn every_choice_parses_from_its_name_and_prints_it() {
        for (n, e) in Experiments::ALL {
            assert_eq!(n.parse::<Experiments>(), Ok(*e));
            assert_eq!(e.to_string(), *n);
        }
        for (n, l) in Labels::ALL {
            assert_eq!(n.parse::<Labels>(), Ok(*l));
        }
        for (n, p) in Places::ALL {
            assert_eq!(n.parse::<Places>(), Ok(*p));
        }
        let e = "best".parse::<Experiments>().expect_err("not a name");
        assert_eq!(e, "experiments is `carry` or `fit` or `paper`, not `best`");
        assert_eq!(
            Policy::default().to_string(),
            "experiments carry, labels clear, places cover"
        );
    }
}
