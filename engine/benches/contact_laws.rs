//! ns per contact of composed contact laws: a part that is off must cost nothing.
//!
//! Each law evaluates the same 4096 sphere–sphere contacts (varied overlaps, approach speeds,
//! tangential velocities and spins) with their own histories, as one time step's pair loop does.
//! Run: `cargo bench -p dembench-engine --bench contact_laws`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use engine::contact::geometry::{sphere_sphere, BodyState};
use engine::contact::normal::{LinearSpringDashpot, LudingHysteretic};
use engine::contact::tangential::{Off, RollingResistance, SlidingFriction, TorsionResistance};
use engine::contact::tangential_spring::CoulombSpring;
use engine::contact::{ContactKinematics, ContactLaw, Law, PairProperties};
use engine::Vec3;
use std::hint::black_box;

const N: usize = 4096;
const DT: f64 = 1.0e-7;

fn contacts() -> Vec<ContactKinematics> {
    let mut s = 1u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..N)
        .map(|_| {
            let xa = Vec3::zeros();
            let dir = Vec3::new(1.0, 0.2 * rnd(), 0.2 * rnd()).normalize();
            let xb = dir * (1.0e-3 - 2.0e-5 * (rnd() + 0.6));
            let va = Vec3::new(rnd(), rnd(), rnd());
            let wa = Vec3::new(rnd(), rnd(), rnd()) * 500.0;
            let (vb, wb) = (Vec3::zeros(), Vec3::zeros());
            let body = |x, v, w| BodyState {
                position: x,
                velocity: v,
                spin: w,
                radius: 5.0e-4,
            };
            sphere_sphere(body(&xa, &va, &wa), body(&xb, &vb, &wb)).expect("overlapping")
        })
        .collect()
}

fn spring(k: f64, mu: f64) -> CoulombSpring {
    CoulombSpring {
        stiffness: k,
        damping: 1.0e-4,
        mu_static: mu,
        mu_dynamic: 0.8 * mu,
    }
}

fn bench_law<L: Law>(c: &mut Criterion, name: &str, law: L) {
    let kin = contacts();
    let pair = PairProperties {
        reduced_mass: 5.0e-7,
        reduced_radius: 2.5e-4,
        partner_a: 0,
        partner_b: 0,
        frictionless: false,
    };
    let mut group = c.benchmark_group("contact_law");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function(name, |b| {
        b.iter_batched_ref(
            || vec![L::History::default(); N],
            |history| {
                let mut sum = Vec3::zeros();
                for (k, h) in kin.iter().zip(history.iter_mut()) {
                    let f = law.evaluate(black_box(k), &pair, h);
                    sum += f.force_on_a + f.torque_on_a;
                }
                black_box(sum)
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

fn laws(c: &mut Criterion) {
    let linear = LinearSpringDashpot::<f64>::with_restitution(1000.0, 0.5);
    bench_law(c, "linear", ContactLaw::normal_only(linear));
    bench_law(
        c,
        "linear+sliding",
        ContactLaw::<_, _, Off, Off, false> {
            normal: linear,
            sliding: SlidingFriction {
                spring: spring(285.7, 0.5),
                dt: DT,
            },
            rolling: Off,
            torsion: Off,
        },
    );
    bench_law(
        c,
        "luding+sliding+rolling+torsion",
        ContactLaw::<_, _, _, _, false> {
            normal: LudingHysteretic::new(1000.0, 3000.0, 300.0, 0.05, 1.0e-3, false),
            sliding: SlidingFriction {
                spring: spring(285.7, 0.5),
                dt: DT,
            },
            rolling: RollingResistance {
                spring: spring(100.0, 0.1),
                dt: DT,
            },
            torsion: TorsionResistance {
                spring: spring(100.0, 0.1),
                dt: DT,
            },
        },
    );
    // The same laws in f32 (the kinematics rounded in, the forces widened out, as in a run).
    bench_law(
        c,
        "linear+sliding/f32",
        ContactLaw::<_, _, Off, Off, false> {
            normal: LinearSpringDashpot::<f32>::with_restitution(1000.0, 0.5),
            sliding: SlidingFriction {
                spring: spring(285.7, 0.5).cast::<f32>(),
                dt: DT as f32,
            },
            rolling: Off,
            torsion: Off,
        },
    );
    bench_law(
        c,
        "luding+sliding+rolling+torsion/f32",
        ContactLaw::<_, _, _, _, false> {
            normal: LudingHysteretic::<f32>::new(1000.0, 3000.0, 300.0, 0.05, 1.0e-3, false),
            sliding: SlidingFriction {
                spring: spring(285.7, 0.5).cast::<f32>(),
                dt: DT as f32,
            },
            rolling: RollingResistance {
                spring: spring(100.0, 0.1).cast::<f32>(),
                dt: DT as f32,
            },
            torsion: TorsionResistance {
                spring: spring(100.0, 0.1).cast::<f32>(),
                dt: DT as f32,
            },
        },
    );
}

criterion_group!(benches, laws);
criterion_main!(benches);
