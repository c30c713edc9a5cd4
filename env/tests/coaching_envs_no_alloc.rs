//! A coaching-env step — one whole trial at 1 kHz plus the learner's update — allocates nothing, in both tasks.

use coachgym_env::session::{
    Action, BallReturnEnv, BallReturnEnvConfig, Env, TargetHittingEnv, TargetHittingEnvConfig,
};
use coachgym_tests::alloc_counter::{allocations_in, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn steps_allocate_nothing(env: &mut dyn Env) {
    env.reset(3);
    let a = Action {
        alpha: 0.5,
        c: env.action_space().c_max.min(1.0) * 0.9,
    };
    for n in 0..env.protocol().len() {
        let (count, step) = allocations_in(|| env.step(a));
        step.unwrap();
        assert_eq!(count, 0, "trial {n} allocated {count} times");
    }
}

#[test]
fn ball_return_steps_allocate_nothing() {
    steps_allocate_nothing(&mut BallReturnEnv::new(BallReturnEnvConfig::default()).unwrap());
}

#[test]
fn target_hitting_steps_allocate_nothing() {
    steps_allocate_nothing(&mut TargetHittingEnv::new(TargetHittingEnvConfig::default()).unwrap());
}

#[test]
fn steps_recording_scenes_allocate_nothing_either() {
    // The scene recorder's buffers are allocated once, when recording starts.
    let mut br = BallReturnEnv::new(BallReturnEnvConfig::default()).unwrap();
    br.record_scenes(true);
    steps_allocate_nothing(&mut br);
    assert!(br.scene().last.is_some());
    let mut th = TargetHittingEnv::new(TargetHittingEnvConfig::default()).unwrap();
    th.record_scenes(true);
    steps_allocate_nothing(&mut th);
    assert!(th.scene().last.is_some());
}

#[test]
fn the_counter_counts() {
    assert!(allocations_in(|| std::hint::black_box(vec![1u8; 16])).0 > 0);
}
