//! The user docs stay true: the parameter table in docs/parameters.md is what the model
//! description says (regenerate with `hydrowave parameters --out docs/parameters.md`), and the
//! check notices a changed range; the README and docs never point outside the repository.
use hydrowave::docs::{parameters, parameters_markdown};
use hydrowave::model::params::VARIABLES;

#[test]
fn the_parameter_table_matches_the_model_description() {
    let file = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/parameters.md"))
        .expect("docs/parameters.md exists");
    assert!(
        file == parameters(),
        "docs/parameters.md is out of date: run `hydrowave parameters --out docs/parameters.md`"
    );
}

#[test]
fn the_check_notices_a_changed_range() {
    let mut vars = VARIABLES.to_vec();
    let v = vars
        .iter_mut()
        .find(|v| v.name == "supply.pressure")
        .unwrap();
    v.max *= 2.0;
    assert_ne!(parameters_markdown(&vars), parameters());
}

#[test]
fn no_user_doc_points_outside_the_repository() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut files = vec![format!("{root}/README.md")];
    for e in std::fs::read_dir(format!("{root}/docs")).unwrap() {
        files.push(e.unwrap().path().display().to_string());
    }
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        assert!(
            !text.contains("../shared"),
            "{f} points to ../shared, which a user does not have"
        );
    }
}

/// The root element's `version` attribute of a model description.
fn root_version(xml: &str) -> &str {
    let root = &xml[xml.find("<fmiModelDescription").expect("a root element")..];
    let at = root.find(" version=\"").expect("a version attribute") + 10;
    &root[at..at + root[at..].find('"').unwrap()]
}

#[test]
fn one_version_from_cargo_toml_everywhere() {
    let cargo =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let line = cargo
        .lines()
        .find(|l| l.starts_with("version = "))
        .expect("Cargo.toml states a version");
    let version = line.trim_start_matches("version = ").trim_matches('"');
    assert_eq!(root_version(hydrowave::package::MODEL_DESCRIPTION), version);
    let md3 = hydrowave::package3::model_description(&[]).unwrap();
    assert_eq!(root_version(&md3), version);
    let cli = std::process::Command::new(env!("CARGO_BIN_EXE_hydrowave"))
        .arg("--version")
        .output()
        .unwrap();
    assert_eq!(
        String::from_utf8_lossy(&cli.stdout).trim(),
        format!("hydrowave {version}")
    );
    assert!(parameters().contains(&format!("HydroWave {version}.")));
}
