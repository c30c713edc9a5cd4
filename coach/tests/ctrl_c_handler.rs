//! A sweep whose Ctrl-C handler cannot be installed does not start (it could not be interrupted without
//! losing work), and says so in one line. Its own test binary: it installs a handler first.

use clap::Parser;
use coachgym_coach::cli::{run, Cli};

#[test]
fn a_sweep_that_cannot_install_its_ctrl_c_handler_refuses_to_start() {
    ctrlc::set_handler(|| {}).expect("the first handler of this process installs");
    let out = std::env::temp_dir().join(format!("coachgym-ctrlc-{}", std::process::id()));
    let small = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/sweep_small.toml");
    let cli = Cli::try_parse_from([
        "coachgym",
        "sweep",
        "--config",
        small,
        "--learners",
        "2",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    let e = run(cli).unwrap_err().to_string();
    assert!(
        e.starts_with("cannot install the Ctrl-C handler") && !e.contains('\n'),
        "{e}"
    );
    assert!(
        !out.join("results").exists() && !out.join("results.jsonl").exists(),
        "nothing ran before the refusal"
    );
}
