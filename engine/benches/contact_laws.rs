//! ns per contact of composed contact laws: a part that is off must cost nothing (as a type)
//! or next to nothing (as a flag).
//!
//! Each law evaluates the same 4096 sphere–sphere contacts (varied overlaps, approach speeds,
//! tangential velocities and spins) with their own histories, as one time step's pair loop does.
//! Run: `cargo bench -p dembench-engine --bench contact_laws`.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use engine::contact::friction::{
    CoulombParams, Off, RollingResistance, SlidingFriction, TorsionResistance,
};
use engine::contact::geometry::{sphere_sphere, BodyState};
use engine::contact::normal::{LinearSpringDashpot, LudingHysteretic, LudingParams};
use engine::contact::real::Real;
use engine::contact::StepContext;
use engine::contact::{ContactContext, ContactKinematics, ContactLaw, Law, PairProperties};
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
            sphere_sphere(body(&xa, &va, &wa), body(&xb, &vb, &wb), 0.0).expect("overlapping")
        })
        .collect()
}

fn spring<S: Real>(k: f64, mu: f64) -> engine::contact::friction::CoulombSpring<S> {
    CoulombParams {
        stiffness: k,
        damping: 1.0e-4,
        mu_static: mu,
        mu_dynamic: Some(0.8 * mu),
    }
    .spring()
}

fn bench_law<L: Law>(c: &mut Criterion, name: &str, law: L) {
    let kin = contacts();
    let pair = PairProperties {
        reduced_mass: 5.0e-7,
        reduced_radius: 2.5e-4,
        partner_a: 0,
        partner_b: 0,
        frictionless: false,
        wall: false,
    };
    let step = StepContext::at(0.0, DT);
    let context = ContactContext {
        step: &step,
        a: 0,
        b: Some(1),
    };
    let mut group = c.benchmark_group("contact_law");
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function(name, |b| {
        b.iter_batched_ref(
            || vec![L::History::default(); N],
            |history| {
                let mut sum = Vec3::zeros();
                for (k, h) in kin.iter().zip(history.iter_mut()) {
                    let f = law.evaluate(black_box(k), &pair, &context, h);
                    sum += f.force_on_a + f.torque_on_a;
                }
                black_box(sum)
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

fn luding<S: Real>() -> LudingHysteretic<S> {
    LudingHysteretic::new(&LudingParams {
        k1: 1000.0,
        k2_max: 3000.0,
        kc: 300.0,
        phi_f: 0.05,
        damping: 1.0e-3,
        constant_k2: false,
        limit_force: false,
        wall_contacts: Default::default(),
    })
}

/// The compositions a run selects (`contact::select`), and beside them the alternatives the
/// selection decided against: a part that is off as a type (`Off`) or as a flag (`None`), and
/// the rolling and torsion parts as types instead of `Option`s.
fn laws(c: &mut Criterion) {
    let linear = LinearSpringDashpot::<f64>::with_restitution(1000.0, 0.5);
    bench_law(c, "linear", ContactLaw::normal_only(linear));
    let sliding = SlidingFriction {
        spring: spring(285.7, 0.5),
    };
    bench_law(
        c,
        "linear+sliding",
        ContactLaw {
            normal: linear,
            sliding,
            rolling: Off,
            torsion: Off,
            non_negative: false,
            compressive_load: false,
        },
    );
    bench_law(
        c,
        "linear+sliding/clamped",
        ContactLaw {
            normal: linear,
            sliding,
            rolling: Off,
            torsion: Off,
            non_negative: true,
            compressive_load: false,
        },
    );
    bench_law(
        c,
        "linear+sliding/spin-off-as-flags",
        ContactLaw {
            normal: linear,
            sliding,
            rolling: None::<RollingResistance<f64>>,
            torsion: None::<TorsionResistance<f64>>,
            non_negative: false,
            compressive_load: false,
        },
    );
    let rolling = RollingResistance {
        spring: spring(100.0, 0.1),
    };
    let torsion = TorsionResistance {
        spring: spring(100.0, 0.1),
    };
    bench_law(
        c,
        "luding+sliding+rolling+torsion",
        ContactLaw {
            normal: luding::<f64>(),
            sliding,
            rolling: Some(rolling),
            torsion: Some(torsion),
            non_negative: false,
            compressive_load: false,
        },
    );
    bench_law(
        c,
        "luding+sliding+rolling+torsion/parts-as-types",
        ContactLaw {
            normal: luding::<f64>(),
            sliding,
            rolling,
            torsion,
            non_negative: false,
            compressive_load: false,
        },
    );
    bench_law(
        c,
        "luding+sliding+rolling/torsion-off-as-flag",
        ContactLaw {
            normal: luding::<f64>(),
            sliding,
            rolling: Some(rolling),
            torsion: None::<TorsionResistance<f64>>,
            non_negative: false,
            compressive_load: false,
        },
    );
    bench_law(
        c,
        "luding+sliding+rolling/torsion-off-as-type",
        ContactLaw {
            normal: luding::<f64>(),
            sliding,
            rolling,
            torsion: Off,
            non_negative: false,
            compressive_load: false,
        },
    );
    // The same laws in f32 (the kinematics rounded in, the forces widened out, as in a run).
    let sliding32 = SlidingFriction {
        spring: spring::<f32>(285.7, 0.5),
    };
    bench_law(
        c,
        "linear+sliding/f32",
        ContactLaw {
            normal: LinearSpringDashpot::<f32>::with_restitution(1000.0, 0.5),
            sliding: sliding32,
            rolling: Off,
            torsion: Off,
            non_negative: false,
            compressive_load: false,
        },
    );
    bench_law(
        c,
        "luding+sliding+rolling+torsion/f32",
        ContactLaw {
            normal: luding::<f32>(),
            sliding: sliding32,
            rolling: Some(RollingResistance {
                spring: spring::<f32>(100.0, 0.1),
            }),
            torsion: Some(TorsionResistance {
                spring: spring::<f32>(100.0, 0.1),
            }),
            non_negative: false,
            compressive_load: false,
        },
    );
}

criterion_group!(benches, laws);
criterion_main!(benches);
