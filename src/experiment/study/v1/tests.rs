use super::super::choice::{gait_parameters, Value};
use super::super::plan::{self, Design};
use super::*;
use crate::experiment::claims::RANDOM_TWO;
use crate::experiment::config::load_environment;

/// The shipped v1 plan, its base replaced by `base`.
fn v1_over(base: &str) -> StudyPlan {
    let text = plan::SHIPPED_PLANS
        .iter()
        .find(|(n, _)| *n == "v1")
        .expect("v1 is shipped")
        .1
        .replace("base = \"original\"", &format!("base = \"{base}\""));
    let file = plan::parse(&text, "v1.toml").unwrap();
    let Design::V1(v) = &file.design else {
        panic!("v1 is a v1 design")
    };
    StudyPlan::from_plan(&file, v, false).unwrap()
}

#[test]
fn settings_resolve_to_the_same_configs_as_their_config_files() {
    let plan = v1_over("shipped");
    let d = plan.config(&Setting::defaults()).unwrap();
    assert_eq!(
        d.to_toml(),
        ExperimentConfig::shipped().to_toml(),
        "defaults are the shipped world"
    );
    let (s0, t0) = gait_parameters(&d);
    assert_eq!(
        (s0, t0),
        (3.0, 6.0),
        "the calibrated straight step is the default"
    );
    let s = Setting {
        values: vec![("gait_step", Value::Num(s0)), ("gait_turn", Value::Num(t0))],
    };
    assert_eq!(
        plan.config(&s).unwrap().gaits,
        d.gaits,
        "the formula gives the shipped gait table"
    );
    // Over the original world (`--config original`), v1's base: step 5, and its
    // gait_step=3 setting is today's default table.
    let op = v1_over("original");
    assert_eq!(gait_parameters(&op.base_config), (5.0, 6.0));
    let three = Setting {
        values: vec![("gait_step", Value::Num(3.0))],
    };
    assert_eq!(op.config(&three).unwrap().gaits, d.gaits);
    assert_eq!(
        op.choices[0].values,
        vec![Value::Num(3.0)],
        "v1 screened one value"
    );
    let s = Setting {
        values: vec![
            ("light_spread", Value::Num(15.0)),
            ("elite", Value::Word("keep")),
        ],
    };
    let c = plan.config(&s).unwrap();
    assert_eq!(c.sensors.light_spread_deg, 15.0);
    assert_eq!(c.profiles["paper"].light_spread_deg, [15.0, 15.0]);
    assert_eq!(c.profiles["reality-gap"].light_spread_deg, [12.5, 17.5]);
    assert_eq!(c.ga.elite, crate::ga::ElitePolicy::Keep);
    assert_eq!(s.id(), "light_spread=15+elite=keep");
    let l = Setting {
        values: vec![("random_two_layout", Value::Num(4.0))],
    };
    let envs = plan.environments(&l, &d).unwrap();
    assert_eq!(envs.len(), 1);
    assert_eq!(envs[0].name, RANDOM_TWO);
    assert_ne!(
        envs[0].blocks,
        load_environment(RANDOM_TWO, &d).unwrap().blocks
    );
    let two = Setting {
        values: vec![("random_two_layout", Value::Num(2.0))],
    };
    assert_eq!(
        plan.environments(&two, &d).unwrap()[0].blocks,
        load_environment(RANDOM_TWO, &d).unwrap().blocks,
        "the shipped random-two is `envs generate --seed 2`"
    );
}
