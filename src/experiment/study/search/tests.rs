use super::super::plan::{self, Design};
use super::*;

fn v2(quick: bool) -> SearchStudy {
    let file = plan::load(Path::new("v2")).unwrap();
    let Design::Search(p) = &file.design else {
        panic!("v2 is a search design")
    };
    SearchStudy::new(&file, p, quick).unwrap()
}

/// Pinned: the study folder `studies/v2/` was started with this origin. A change to the
/// shortest-path search that moves it would start another study's sweeps there.
#[test]
fn the_v2_layout_rule_picks_envs_generate_seed_21() {
    let s = v2(false);
    assert_eq!(s.layout, 21);
    assert!(
        s.layout_detour >= 1.5 && s.layout_detour < 1.6,
        "{}",
        s.layout_detour
    );
    assert_eq!(s.origin().id(), "random_two_layout=21");
}

#[test]
fn rung_zero_holds_the_origin_every_value_alone_and_distinct_joint_draws() {
    let s = v2(false);
    let first = s.first_rung();
    assert_eq!(first.len(), s.plan.settings);
    assert_eq!(first[0], s.origin());
    let alone: Vec<Setting> = s
        .alone()
        .into_iter()
        .filter(|(c, _)| c.calibratable())
        .map(|x| x.1)
        .collect();
    assert_eq!(alone.len(), 15);
    assert_eq!(&first[1..16], alone.as_slice());
    let mut ids: Vec<String> = first.iter().map(Setting::id).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), first.len(), "no setting twice");
    // [paper] choices are never searched.
    for x in &first {
        assert!(
            x.values
                .iter()
                .all(|(k, _)| *k != "gait_noise_s" && *k != "start_spread"),
            "{}",
            x.id()
        );
    }
    assert_eq!(
        s.first_rung(),
        first,
        "the draws are keyed: the same every time"
    );
}

/// A world whose claim probabilities are `p` with intervals `iv`.
fn world(id: &'static str, p: [f64; 6], iv: [(f64, f64); 6]) -> WorldResult {
    WorldResult {
        setting: if id.is_empty() {
            Setting::defaults()
        } else {
            Setting {
                values: vec![("gait_step", Value::Num(id.len() as f64))],
            }
        },
        seeds: "301..340".into(),
        probs: crate::experiment::claims::Probabilities {
            seeds: 40,
            experiments: 2000,
            probability: p.map(Some),
            plain: [None; 6],
            supplementary: [None; 3],
            quantities: Vec::new(),
        },
        curves: Vec::new(),
        specialisation: Vec::new(),
        intervals: Some(iv.map(Some)),
        true_curves: Vec::new(),
    }
}

#[test]
fn the_adoption_rule_needs_more_claims_each_added_one_above_the_default() {
    let z = [(0.0, 0.0); 6];
    let default = world("", [0.6, 0.1, 0.0, 0.0, 0.3, 0.0], z);
    // One more claim (5), its interval's lower end 0.35 above the default's 0.3: adopted.
    let mut iv = z;
    iv[4] = (0.35, 0.8);
    let w = world("w", [0.6, 0.1, 0.0, 0.0, 0.55, 0.0], iv);
    assert!(adoption(&default, &w).0, "{}", adoption(&default, &w).1);
    // The same claim with a lower end at 0.3: not above the default's probability.
    iv[4] = (0.3, 0.8);
    let w = world("w", [0.6, 0.1, 0.0, 0.0, 0.55, 0.0], iv);
    let (ok, why) = adoption(&default, &w);
    assert!(!ok && why.contains("claim 5 is added"), "{why}");
    // As many claims as the default (one lost, one gained): not strictly more.
    let w = world("w", [0.4, 0.1, 0.0, 0.0, 0.55, 0.0], [(0.4, 0.9); 6]);
    let (ok, why) = adoption(&default, &w);
    assert!(!ok && why.contains("not strictly more"), "{why}");
    // The default itself never replaces the default.
    assert!(!adoption(&default, &default).0);
}

#[test]
fn the_objective_ranks_claims_then_the_sum_then_the_id() {
    let z = [(0.0, 0.0); 6];
    let a = world("a", [0.6, 0.6, 0.0, 0.0, 0.0, 0.0], z);
    let b = world("bb", [0.9, 0.4, 0.4, 0.4, 0.4, 0.4], z);
    let c = world("ccc", [0.6, 0.7, 0.0, 0.0, 0.0, 0.0], z);
    let mut v = [b.clone(), a.clone(), c.clone()];
    v.sort_by(rank);
    // a and c reproduce two claims, b one (despite the larger sum); c's sum is larger.
    let ids: Vec<String> = v.iter().map(|w| w.setting.id()).collect();
    assert_eq!(ids, [c.setting.id(), a.setting.id(), b.setting.id()]);
}

#[test]
fn the_stages_use_their_own_evaluation_seeds() {
    let s = v2(false);
    let o = s.origin();
    let seed = |a: u64| s.config(&o, a, a).unwrap().evaluation.seed;
    assert_eq!(seed(1), 1000003);
    assert_eq!(seed(201), 2000003);
    assert_eq!(seed(301), 3000017);
    assert_eq!(s.bootstrap(&o, 301, 340).unwrap(), (2000, 3000047));
    assert_eq!(s.intervals(&o, 201, 215), Some((200, 400, 2000029)));
}
