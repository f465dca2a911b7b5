//! Staged cases: the YADE stage script, and the series and measures every code's rows make.

mod common;

use harness::backend::yade_staged;
use harness::case::build;
use harness::measure::staged;

/// The YADE script of the 3D pressure–compression case (particle lines left out).
#[test]
fn yade_script_of_the_3d_pc_case() {
    let built = build::build(&common::shipped("staged/pc-3d")).unwrap();
    let script = yade_staged::script(&built, 375).unwrap();
    // Particle lines `  (x, y, z, r),` left out; the stage table's `  (step, [...]),` kept.
    let kept: Vec<&str> = script
        .lines()
        .filter(|l| !l.starts_with("  (") || l.contains('['))
        .collect();
    insta::assert_snapshot!("yade_staged_script", kept.join("\n"));
}

/// Rows of walls that hold their initial points while the particles push with known forces,
/// then a top wall lowered by 1 % of the height: the series has the stresses F/A and the
/// strain, the stage each row falls in and the solid fraction; the measures read them back.
#[test]
fn rows_make_the_staged_series_and_its_measures() {
    let built = build::build(&common::shipped("staged/pc-3d")).unwrap();
    let scene = &built.scene;
    let n = scene.walls.len();
    let axis = |k: usize| scene.walls[k].axis().unwrap();
    let point = |k: usize| scene.walls[k].point[axis(k)];
    let span = |a: usize| {
        let (lo, hi) = (0..n)
            .filter(|&k| axis(k) == a)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), k| {
                (l.min(point(k)), h.max(point(k)))
            });
        hi - lo
    };
    let (wx, wy, h) = (span(0), span(1), span(2));
    let top = (0..n).find(|&k| scene.walls[k].name == "top").unwrap();
    let right = (0..n).find(|&k| scene.walls[k].name == "right").unwrap();
    // σ_a = 1000 Pa on the top wall, σ_l = 500 Pa on the right wall: the particles push each
    // wall against its normal.
    let (sa, sl) = (1000.0, 500.0);
    let dt = scene.dt;
    let end = scene.steps;
    let mut rows = Vec::new();
    for step in [0, end / 2, end] {
        let lowered = if step == end { 0.01 * h } else { 0.0 };
        let mut row = vec![step as f64 * dt];
        for k in 0..n {
            row.push(point(k) - if k == top { lowered } else { 0.0 });
        }
        for k in 0..n {
            let f = if k == top {
                sa * wx * wy
            } else if k == right {
                sl * wy * h
            } else {
                0.0
            };
            let normal = scene.walls[k].normal;
            row.extend((-f * normal).iter());
        }
        rows.push(row);
    }
    let series = yade_staged::series(&built, &rows).unwrap();
    let col = |name: &str| series.column(name).unwrap();
    let (ea, a, l, stage, phi) = (
        col("axial_strain"),
        col("axial_stress"),
        col("lateral_stress"),
        col("stage"),
        col("solid_fraction"),
    );
    assert_eq!(ea[0], 0.0);
    assert!((ea[2] - 0.01).abs() < 1e-12, "{}", ea[2]);
    assert!((a[0] - sa).abs() < 1e-9 * sa, "{}", a[0]);
    // Lowering the top wall shrinks the lateral face, so σ_l = F/(W·0.99 H).
    assert!((l[2] - sl / 0.99).abs() < 1e-9 * sl, "{}", l[2]);
    let stage_of = |t: f64| {
        built
            .stages
            .iter()
            .rposition(|s| (s.start_step as f64) * dt < t - 1e-9 * dt)
            .unwrap_or(0) as f64
    };
    for (s, t) in stage.iter().zip(col("t")) {
        assert_eq!(*s, stage_of(t));
    }
    assert_eq!(stage[2], (built.stages.len() - 1) as f64);
    let solid = staged::solid_volume(scene);
    assert!((phi[0] - solid / (wx * wy * h)).abs() < 1e-12);
    // The measures: the compression stage's last row is the lowered wall.
    let m = staged::measure(&series, scene, &built.stages).unwrap();
    assert_eq!(m["compression.axial_stress"], a[2]);
    assert!((m["compression.solid_fraction"] - phi[2]).abs() < 1e-15);
}

/// The stages' temperatures and adhesion factors become the sintering law's programs: T(t)
/// through every stage's end, a(t) jumping where a stage changes it (from t = 0 for the first).
#[test]
fn stages_make_the_temperature_and_adhesion_programs() {
    use engine::contact::NormalModel;
    let programs = |name: &str| {
        let built = build::build(&common::shipped(name)).unwrap();
        match built.scene.law.normal {
            NormalModel::Sintering(p) => (
                p.temperature.points().to_vec(),
                p.adhesion.map(|a| a.points().to_vec()),
            ),
            other => panic!("{name}: {}", other.name()),
        }
    };
    let close = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x[0] - y[0]).abs() < 1e-12 && x[1] == y[1])
    };
    let (t, a) = programs("staged/sintering-2d");
    let expected = [
        [0.0, 300.0],
        [0.15, 300.0],
        [0.25, 900.0],
        [0.4, 900.0],
        [0.5, 300.0],
        [0.65, 300.0],
        [0.75, 300.0],
        [1.05, 300.0],
    ];
    assert!(close(&t, &expected), "{t:?}");
    assert_eq!(a, None);
    let (t, a) = programs("staged/healing-2d-early");
    assert!(close(&t, &[[0.0, 300.0]]), "{t:?}");
    let a = a.unwrap();
    assert!(close(&a, &[[0.0, 1.0], [0.5, 1.0], [0.5, 5.0]]), "{a:?}");
    let (_, a) = programs("staged/healing-2d-strong");
    assert!(close(&a.unwrap(), &[[0.0, 5.0]]));
}
