//! Every example scene is a scene of `incline::catalogue`: each `examples/*.toml`, parsed by the
//! CLI's scene reader, equals (field for field, `Scene: PartialEq`) the catalogue scene of its
//! stem, and every example file and every catalogue example is accounted for.

use crate::examples_dir;
use granbc_cli::incline::Incline;
use granbc_cli::scene_io::load_scene;
use incline::catalogue;

#[test]
fn every_example_equals_its_catalogue_scene() {
    let mut stems: Vec<String> = std::fs::read_dir(examples_dir())
        .expect("examples/ exists")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    stems.sort();
    let reference = catalogue::examples();
    let mut listed: Vec<String> = reference.iter().map(|(s, _)| (*s).to_string()).collect();
    listed.sort();
    assert_eq!(
        stems, listed,
        "examples/*.toml and incline::catalogue::examples() differ"
    );
    for (stem, scene) in reference {
        let path = examples_dir().join(format!("{stem}.toml"));
        let doc = load_scene::<Incline>(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(doc.scene, scene, "{stem}.toml is not its catalogue scene");
    }
}

/// The examples write π/6 as `PI / 6.0`; the Figs. 4.2–4.9 reference scenes use `FRAC_PI_6`, one
/// ulp away: the Fig. 4.2 example is the Fig. 4.2 bed but for that ulp (catalogue module docs).
#[test]
fn the_fig4_2_example_is_the_fig4_2_bed_one_ulp_in_theta_apart() {
    let doc = load_scene::<Incline>(&examples_dir().join("fig4_02_bed_holdup.toml")).unwrap();
    let mut bed = catalogue::fig4_2_bed(catalogue::BED_M_T);
    assert_ne!(doc.scene, bed);
    let theta = bed.base.theta.unwrap();
    bed.base.theta = Some(f64::from_bits(theta.to_bits() - 1));
    assert_eq!(doc.scene, bed);
}
