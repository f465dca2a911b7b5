//! Results depend neither on the number of threads nor on the order of the particles in
//! memory, and pair forces obey Newton's third law. One side wall is stress-controlled, so the
//! wall forces, summed over particles, move it: their summation order must not depend on the
//! threads or the particles' order either.

mod common;

use engine::contact::friction::CoulombParams;
use engine::contact::normal::LinearParams;
use engine::contact::{LawSpec, NormalModel, TangentialModel};
use engine::observe::{NoObserver, Observer, ParticleSums, StepView};
use engine::simulation::{run, Scene, Stepper};

use engine::wall::Wall;
use engine::wall::{Pressure, StressControl, WallArea, WallControl};
use engine::Vec3;

/// A dense, polydisperse column of spheres falling into a box.
fn scene(steps: u64) -> Scene {
    let particles = common::sphere_column([12, 12, 12], 99, None);
    let wall = |name: &str, p: Vec3, n: Vec3, k| Wall::new(name, p, n, k).unwrap();
    Scene {
        particles,
        walls: vec![
            wall("floor", Vec3::zeros(), Vec3::z(), 1),
            wall("x0", Vec3::zeros(), Vec3::x(), 2),
            wall("x1", Vec3::repeat(0.0132), -Vec3::x(), 3),
        ],
        elastic: vec![
            None,
            Some(engine::material::Elastic::RIGID),
            Some(engine::material::Elastic::RIGID),
            Some(engine::material::Elastic::RIGID),
        ],
        gravity: Vec3::new(0.0, 0.0, -9.81),
        dt: 1.0e-6,
        steps,
        // Friction parts carry history across neighbour-list rebuilds.
        law: LawSpec {
            normal: NormalModel::Linear(LinearParams {
                stiffness: 1000.0,
                damping: None,
                restitution: Some(0.5),
                limit_force: false,
                restitution_rule: engine::contact::normal::calibrate::RestitutionRule::Realised,
            }),
            tangential: Some(TangentialModel::Sliding(CoulombParams {
                stiffness: 285.7,
                damping: 0.0,
                mu_static: 0.5,
                mu_dynamic: Some(0.4),
            })),
            rolling: Some(CoulombParams {
                stiffness: 100.0,
                damping: 0.0,
                mu_static: 0.1,
                mu_dynamic: None,
            }),
            torsion: None,
            friction_load: Default::default(),
        },
        skin: None,
        max_overlap_fraction: 0.5,
        wall_controls: vec![
            WallControl::Fixed,
            WallControl::Fixed,
            WallControl::Stress(StressControl {
                pressure: Pressure::Constant(100.0),
                mass: 1.0e-3,
                damping: 0.1,
                area: WallArea::Constant(1.0e-4),
            }),
        ],
        meshes: Vec::new(),
        wall_stages: Vec::new(),
        dimension: engine::dimension::Dimension::Three,
        integrator: Default::default(),
        precision: Default::default(),
        spatial_sort: Default::default(),
        periodic: None,
    }
}

/// The same column made periodic along y, shifted by half the box so that its rows meet across
/// the y faces (the engine brings the shifted positions back into the box at its first list).
fn periodic_scene(steps: u64) -> Scene {
    let mut s = scene(steps);
    for x in &mut s.particles.position {
        x.y += 0.0066;
    }
    s.periodic = Some(engine::boundary::PeriodicBox::new(
        Vec3::zeros(),
        Vec3::repeat(0.0132),
        [false, true, false],
    ));
    s
}

struct Final(Vec<Vec3>, Vec<Vec3>, Vec3);

impl Observer for Final {
    /// The state after the last step only, so that the run drifts ahead everywhere else.
    fn reads_state(&self, _step: u64) -> bool {
        false
    }

    fn observe(&mut self, view: &StepView<'_>) {
        if view.step == view.total_steps {
            self.0 = view.state.position.clone();
            self.1 = view.state.velocity.clone();
            self.2 = view.walls[2].point;
        }
    }
}

fn final_state(threads: usize) -> Final {
    final_state_of(threads, scene(3000))
}

fn final_state_of(threads: usize, scene: Scene) -> Final {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut f = Final(Vec::new(), Vec::new(), Vec3::zeros());
        let stats = run(&scene, &mut f).unwrap();
        assert!(stats.neighbor_rebuilds > 1, "the test must cross rebuilds");
        assert!(
            stats.max_contacts > 50,
            "the test must have contacts: {stats:?}"
        );
        f
    })
}

#[test]
fn trajectories_are_bitwise_identical_on_one_and_two_threads() {
    let (one, two) = (final_state(1), final_state(2));
    assert_eq!(one.0, two.0);
    assert_eq!(one.1, two.1);
    assert_eq!(one.2, two.2);
    assert!(
        one.2.x < 0.0132,
        "the stress-controlled wall moved in: {}",
        one.2.x
    );
}

/// The same in a box periodic along y, with pairs across its faces.
#[test]
fn periodic_trajectories_are_bitwise_identical_on_one_and_two_threads() {
    let (one, two) = (
        final_state_of(1, periodic_scene(3000)),
        final_state_of(2, periodic_scene(3000)),
    );
    assert_eq!(one.0, two.0);
    assert_eq!(one.1, two.1);
    // Wrapped at each rebuild: in the box, or out by less than half the skin (0.1 mm).
    assert!(one.0.iter().all(|x| (-1.0e-4..0.0133).contains(&x.y)));
    // Sorting the particles in space changes nothing here either.
    use engine::simulation::SpatialSort;
    assert_eq!(
        sorted(periodic_scene(3000), SpatialSort::Never),
        sorted(periodic_scene(3000), SpatialSort::Always)
    );
}

/// Without walls and gravity, the total momentum is conserved to round-off: every pair force,
/// tangential ones included, is applied equal and opposite.
#[test]
fn pair_forces_conserve_momentum() {
    let mut s = scene(2000);
    s.walls.clear();
    s.wall_controls.clear();
    s.elastic.truncate(1);
    s.gravity = Vec3::zeros();
    struct Momentum(Vec<Vec3>, f64);
    impl Observer for Momentum {
        fn observe(&mut self, view: &StepView<'_>) {
            self.0.push(view.state.momentum());
            self.1 = self.1.max(view.contacts as f64);
        }
    }
    let mut m = Momentum(Vec::new(), 0.0);
    run(&s, &mut m).unwrap();
    assert!(m.1 > 50.0);
    let p0 = m.0[0];
    let scale: f64 = s
        .particles
        .mass
        .iter()
        .zip(&s.particles.velocity)
        .map(|(m, v)| m * v.norm())
        .sum();
    for p in &m.0 {
        assert!((p - p0).norm() < 1e-13 * scale, "{p} vs {p0}");
    }
    run(&s, &mut NoObserver).unwrap();
}

/// Contact history survives neighbour-list rebuilds: rebuilding (almost) every step gives the
/// same trajectories, bit for bit, as rebuilding only when the skin runs out. Were the sliding
/// and rolling springs lost at a rebuild, the frictional forces would differ.
#[test]
fn friction_history_survives_neighbor_rebuilds() {
    let run_with = |skin: Option<f64>| {
        let mut s = scene(3000);
        s.skin = skin;
        let mut f = Final(Vec::new(), Vec::new(), Vec3::zeros());
        let stats = run(&s, &mut f).unwrap();
        (f, stats.neighbor_rebuilds)
    };
    let (lazy, few) = run_with(None);
    let (eager, many) = run_with(Some(1.0e-9));
    assert!(many > 20 * few, "rebuilds: {many} against {few}");
    assert_eq!(lazy.0, eager.0);
    assert_eq!(lazy.1, eager.1);
}

/// A hash of the bits of each array, by particle id.
fn hash_by_id(view_ids: &[u32], arrays: &[&[Vec3]]) -> u64 {
    let mut order: Vec<usize> = (0..view_ids.len()).collect();
    order.sort_by_key(|&i| view_ids[i]);
    // FNV-1a over every component's bits.
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for a in arrays {
        for &i in &order {
            for c in a[i].iter() {
                h = (h ^ c.to_bits()).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}

/// Per step: the hash of the positions, of positions, velocities and spins, and the
/// stress-controlled wall's point; `reads` answers [`Observer::reads_state`].
struct Hashes {
    reads: fn(u64) -> bool,
    x: Vec<u64>,
    all: Vec<u64>,
    wall: Vec<Vec3>,
}

impl Observer for Hashes {
    fn reads_state(&self, step: u64) -> bool {
        (self.reads)(step)
    }

    fn observe(&mut self, view: &StepView<'_>) {
        let s = view.state;
        self.x.push(hash_by_id(&s.id, &[&s.position]));
        let all = [&s.position[..], &s.velocity, &s.angular_velocity];
        self.all.push(hash_by_id(&s.id, &all));
        self.wall.push(view.walls[2].point);
    }
}

/// Where the observer reads no particle, the run does the next step's first half kick and drift
/// inside this step's force pass. The steps it reads are bitwise those of whole steps taken one
/// by one, across list rebuilds and the stress-controlled wall; a step it skips shows the next
/// step's positions (except before an energy check, every 64 steps, and at the last step).
#[test]
fn drifting_ahead_changes_no_step_read() {
    let scene = scene(3000);
    let mut whole = Hashes {
        reads: |_| true,
        x: Vec::new(),
        all: Vec::new(),
        wall: Vec::new(),
    };
    let stats = run(&scene, &mut whole).unwrap();
    assert!(stats.neighbor_rebuilds > 1, "the test must cross rebuilds");
    let mut by_hand = scene.stepper().unwrap();
    by_hand.start().unwrap();
    for _ in 0..30 {
        by_hand.step().unwrap();
    }
    let s = by_hand.state();
    let all = [&s.position[..], &s.velocity, &s.angular_velocity];
    assert_eq!(hash_by_id(&s.id, &all), whole.all[30]);
    let mut sparse = Hashes {
        reads: |step| step.is_multiple_of(10),
        x: Vec::new(),
        all: Vec::new(),
        wall: Vec::new(),
    };
    run(&scene, &mut sparse).unwrap();
    assert_eq!(sparse.all.len(), 3001);
    let mut ahead = 0;
    for step in 0..=3000usize {
        assert_eq!(sparse.wall[step], whole.wall[step], "step {step}");
        if step % 10 == 0 {
            assert_eq!(sparse.all[step], whole.all[step], "step {step}");
        } else if step % 64 != 0 && step < 3000 {
            assert_eq!(sparse.x[step], whole.x[step + 1], "step {step}");
            assert_ne!(sparse.x[step], whole.x[step], "step {step}");
            ahead += 1;
        }
    }
    assert!(ahead > 2500, "{ahead} steps drifted ahead");
}

/// Per step: the particle sums the view carries, and those summed over its state; `asked`
/// answers [`Observer::reads_sums`] and the opposite to [`Observer::reads_state`].
struct Sums {
    asked: bool,
    pass: Vec<Option<ParticleSums>>,
    of_state: Vec<ParticleSums>,
}

impl Observer for Sums {
    fn reads_state(&self, _step: u64) -> bool {
        !self.asked
    }

    fn reads_sums(&self, _step: u64) -> bool {
        self.asked
    }

    fn observe(&mut self, view: &StepView<'_>) {
        self.pass.push(view.sums);
        self.of_state.push(ParticleSums::of(view.state));
    }
}

fn bits(s: &ParticleSums) -> [u64; 5] {
    let x = s.mass_moment;
    [s.translational_energy, s.rotational_energy, x.x, x.y, x.z].map(f64::to_bits)
}

/// The sums the force pass adds up where an observer asks for them (and reads nothing else of
/// the particles, so that the run drifts ahead) are bitwise the sums over the state of whole
/// steps, on one thread and on two; the drifted state's own sums are not.
#[test]
fn the_force_pass_sums_the_particles_as_the_state_does() {
    let scene = scene(600);
    let mut whole = Sums {
        asked: false,
        pass: Vec::new(),
        of_state: Vec::new(),
    };
    run(&scene, &mut whole).unwrap();
    assert!(whole.pass.iter().all(Option::is_none));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut fused = Sums {
            asked: true,
            pass: Vec::new(),
            of_state: Vec::new(),
        };
        pool.install(|| run(&scene, &mut fused)).unwrap();
        let mut ahead = 0;
        for step in 1..=600 {
            let pass = fused.pass[step].expect("the pass added the sums up");
            assert_eq!(bits(&pass), bits(&whole.of_state[step]), "step {step}");
            if bits(&fused.of_state[step]) != bits(&pass) {
                ahead += 1;
            }
        }
        assert!(ahead > 500, "{ahead} of 600 steps drifted ahead");
    }
}

/// The final state of a run, by particle id, and the stress-controlled wall's point.
#[derive(Debug, PartialEq)]
struct ById {
    position: Vec<Vec3>,
    velocity: Vec<Vec3>,
    spin: Vec<Vec3>,
    wall: Vec3,
}

impl ById {
    fn of(sim: &dyn Stepper) -> Self {
        let s = sim.state();
        let n = s.len();
        let mut out = ById {
            position: vec![Vec3::zeros(); n],
            velocity: vec![Vec3::zeros(); n],
            spin: vec![Vec3::zeros(); n],
            wall: sim.walls()[2].point,
        };
        for i in 0..n {
            let id = s.id[i] as usize;
            out.position[id] = s.position[i];
            out.velocity[id] = s.velocity[i];
            out.spin[id] = s.angular_velocity[i];
        }
        out
    }
}

/// Runs the scene's steps, reordering the particles by `order` after `at` steps.
fn reordered(scene: &Scene, at: u64, order: Option<Vec<usize>>) -> ById {
    let mut sim = scene.stepper().unwrap();
    sim.start().unwrap();
    for k in 0..scene.steps {
        if k == at {
            if let Some(order) = &order {
                sim.reorder(order);
            }
        }
        sim.step().unwrap();
    }
    ById::of(&*sim)
}

/// Reordering the particles in the middle of a run (reversed, then shuffled, so that most pairs
/// change which body comes first) gives the trajectories of the run that keeps its order, bit
/// for bit. The sliding springs change sign with the pair's order; were they carried unchanged,
/// the friction forces would turn against the motion they resist.
#[test]
fn reordering_the_particles_mid_run_changes_nothing() {
    let scene = scene(3000);
    let n = scene.particles.len();
    let mut order: Vec<usize> = (0..n).rev().collect();
    let mut seed = 7u64;
    for k in (1..n).rev() {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        order.swap(k, (seed >> 33) as usize % (k + 1));
    }
    let run = |order: Option<Vec<usize>>| reordered(&scene, 1500, order);
    let straight = run(None);
    let reordered = run(Some(order));
    let moved = (0..n)
        .filter(|&i| straight.position[i] != reordered.position[i])
        .count();
    assert_eq!(moved, 0, "{moved} of {n} particles moved elsewhere");
    assert_eq!(straight, reordered);
}

/// Sorting the particles in space at every neighbour-list rebuild changes no trajectory, bit for
/// bit: the same scene sorted and unsorted, compared particle by particle.
#[test]
fn spatial_sorting_changes_nothing() {
    use engine::simulation::SpatialSort;
    let never = sorted(scene(3000), SpatialSort::Never);
    assert_eq!(never, sorted(scene(3000), SpatialSort::Always));
}

/// The final state, by id, of a scene run with the given spatial sorting.
fn sorted(mut scene: Scene, sort: engine::simulation::SpatialSort) -> ById {
    scene.spatial_sort = sort;
    reordered(&scene, u64::MAX, None)
}

/// The particle pass tests a particle only against the walls found within r + range + skin of
/// it at the last list rebuild, while no wall moves; past 32 walls it tests every wall. With
/// the side wall fixed and 30 far walls added (33 in all, none in reach), the column must
/// settle exactly as with its three walls alone, across rebuilds and with walls touched.
#[test]
fn candidate_walls_give_the_sum_over_every_wall() {
    let mut few = scene(3000);
    few.wall_controls[2] = WallControl::Fixed;
    let mut many = few.clone();
    for k in 0..30 {
        let below = Vec3::new(0.0, 0.0, -1.0 - k as f64);
        many.walls
            .push(Wall::new(format!("far{k}"), below, Vec3::z(), 1).unwrap());
        many.wall_controls.push(WallControl::Fixed);
    }
    assert!(many.walls.len() > 32);
    let a = final_state_of(1, few);
    let b = final_state_of(1, many);
    assert!(
        a.0.iter().any(|x| x.z < 6.0e-4),
        "the floor must be touched"
    );
    assert_eq!(a.0, b.0, "positions");
    assert_eq!(a.1, b.1, "velocities");
}

/// The wall contacts the engine keeps (sparse, by chunks of particles) are exactly the spheres
/// that overlap each plane, each listed once, in index then wall order, after every step: with
/// the particles sorted in space at every rebuild, so that the lists are carried through
/// reorderings, and with one wall moving (every wall tested then).
#[test]
fn wall_contacts_are_the_spheres_overlapping_each_wall() {
    use engine::observe::Body;
    struct Check {
        most: usize,
    }
    impl Observer for Check {
        fn observe(&mut self, view: &StepView<'_>) {
            let s = view.state;
            let mut expected = Vec::new();
            for i in 0..s.len() {
                for (w, wall) in view.walls.iter().enumerate() {
                    let overlap = s.radius[i] - wall.distance(&s.position[i]);
                    if overlap > 0.0 {
                        expected.push((i, w, overlap));
                    }
                }
            }
            let listed: Vec<(usize, usize, f64)> = view
                .contacts()
                .filter_map(|c| match c.b {
                    Body::Wall(w) => Some((c.a, w, c.overlap)),
                    Body::Particle(_) => None,
                })
                .collect();
            assert_eq!(listed.len(), expected.len(), "step {}", view.step);
            for (l, e) in listed.iter().zip(&expected) {
                assert_eq!((l.0, l.1), (e.0, e.1), "step {}", view.step);
                assert!((l.2 - e.2).abs() <= 1e-12 * s.radius[e.0], "{l:?} {e:?}");
            }
            self.most = self.most.max(listed.len());
        }
    }
    let mut s = scene(20000);
    s.spatial_sort = engine::simulation::SpatialSort::Always;
    let mut check = Check { most: 0 };
    let stats = run(&s, &mut check).unwrap();
    assert!(stats.neighbor_rebuilds > 1, "the test must cross rebuilds");
    assert!(check.most > 20, "wall contacts at most {}", check.most);
}

/// The pair contacts the engine keeps (sparse, by blocks of neighbour-list slots) are exactly
/// the pairs of spheres that overlap, each listed once, in slot order, with its overlap: checked
/// against every pair of particles, every 100 steps, with the particles sorted in space at every
/// rebuild, so that the contacts are carried through rebuilds and reorderings.
#[test]
fn pair_contacts_are_the_spheres_that_overlap() {
    struct Check {
        most: usize,
        checked: usize,
    }
    impl Observer for Check {
        fn observe(&mut self, view: &StepView<'_>) {
            let listed: Vec<(usize, f64)> = view
                .interacting_pairs()
                .map(|(k, r)| (k, r.overlap))
                .collect();
            assert!(
                listed.windows(2).all(|w| w[0].0 < w[1].0),
                "slot order, each once"
            );
            let walls: usize = view.wall_contacts.iter().map(|c| c.current().len()).sum();
            assert_eq!(listed.len() + walls, view.contacts, "step {}", view.step);
            if !view.step.is_multiple_of(100) {
                return;
            }
            let s = view.state;
            let mut expected = Vec::new();
            for a in 0..s.len() {
                for b in a + 1..s.len() {
                    let overlap = s.radius[a] + s.radius[b] - view.separation(a, b).norm();
                    if overlap > 0.0 {
                        expected.push(([a, b], overlap));
                    }
                }
            }
            let mut got: Vec<([usize; 2], f64)> = listed
                .iter()
                .map(|&(k, overlap)| {
                    let [a, b] = view.pairs[k].map(|i| i as usize);
                    ([a.min(b), a.max(b)], overlap)
                })
                .collect();
            got.sort_by_key(|p| p.0);
            assert_eq!(got.len(), expected.len(), "step {}", view.step);
            for (g, e) in got.iter().zip(&expected) {
                assert_eq!(g.0, e.0, "step {}", view.step);
                assert!((g.1 - e.1).abs() <= 1e-12 * s.radius[e.0[0]], "{g:?} {e:?}");
            }
            self.most = self.most.max(got.len());
            self.checked += 1;
        }
    }
    let mut s = scene(20000);
    s.spatial_sort = engine::simulation::SpatialSort::Always;
    let mut check = Check {
        most: 0,
        checked: 0,
    };
    let stats = run(&s, &mut check).unwrap();
    assert!(stats.neighbor_rebuilds > 1, "the test must cross rebuilds");
    assert!(check.checked > 100);
    assert!(check.most > 200, "pair contacts at most {}", check.most);
}
