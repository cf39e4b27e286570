//! Problems generated on the real RoboCup city in the repository (Sakae:
//! 626 buildings, 1182 roads), whose roads are narrow and fall apart into
//! pieces a ground robot cannot leave.

use itags::domain::icra2021::Icra2021;
use itags::domain::{MapKind, RobocupMapFile};
use itags::motion::Motion;
use itags::motion::unreachable;
use itags::problem::{PlannerKind, Problem};

fn sakae() -> MapKind {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/maps/robocup-sakae/map.gml");
    MapKind::Robocup(RobocupMapFile::load(&path, 1.0).unwrap())
}

#[test]
fn problems_on_a_real_city_are_valid_where_scenario_places_are_too_tight() {
    // Sakae: some civilians stand closer to a building than a ground
    // robot's radius; seed 14 drew one for a task only ground robots can
    // do, and was invalid.
    let params = Icra2021 {
        map: sakae(),
        ..Icra2021::default()
    };
    for seed in 12..16 {
        let file = params.generate(seed);
        if let Err(r) = Problem::from_file(&file, None) {
            panic!("seed {seed}: {}", r.render(None));
        }
    }
}

#[test]
fn problems_on_a_real_city_can_be_solved() {
    // Drawn as they came, seeds 0 and 13 put a site on a piece of road the
    // ground robots cannot reach, where the aerial robots alone carry too
    // little: infeasible. They are drawn again, and keep their names.
    let params = Icra2021 {
        map: sakae(),
        ..Icra2021::default()
    };
    for seed in [0, 13] {
        let file = params.generate(seed);
        assert_eq!(file.name, format!("icra2021-{seed}"));
        let (problem, _) = Problem::from_file(&file, None).unwrap();
        let motion = Motion::new(&problem, PlannerKind::Visibility, 0);
        assert_eq!(unreachable(&problem, &motion), None, "seed {seed}");
        assert_eq!(file, params.generate(seed), "seed {seed}: the same again");
    }
}
