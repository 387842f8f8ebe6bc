//! Oracle 2: M(q) is symmetric and positive definite at random configurations of every model,
//! its sparsity is its declared tree's (`ModelInfo::mass_paths`), along which each model's
//! emitted factorization (`Model::factor_mass`, `solve_mass`) gives the general one's
//! (`tree_ldl`) bit for bit and solves as nalgebra's dense Cholesky does, and
//! `dynamics` agrees with `mass_matrix`, `bias_forces` and `nonconservative_forces`.

mod common;

use common::{defaults, max_abs, max_abs_diff, random_point, sampling, Rng};
use nalgebra::DMatrix;
use occupant_generated::tree_ldl;
use occupant_generated::{CoordinateKind, MODELS};

const STATES: usize = 1000;

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for (index, model) in MODELS.iter().enumerate() {
        let info = model.info();
        let (nq, p) = (info.nq(), defaults(*model));
        let s = sampling(info);
        let mut rng = Rng::new(100 + index as u64);
        let mut mass = vec![0.0; nq * nq];
        let (mut worst_sym, mut min_ratio, mut worst_solve) = (0.0f64, f64::INFINITY, 0.0f64);
        let paths = info.mass_paths;
        assert_eq!(paths.len(), nq, "{}", info.name);
        // A tree: each path is its last coordinate's path and that coordinate.
        for path in paths {
            if let Some((&parent, rest)) = path.split_last() {
                assert_eq!(paths[parent], rest, "{}: {paths:?}", info.name);
            }
        }
        let tree_pairs: usize = paths.iter().map(|p| p.len()).sum();
        for k in 0..STATES {
            // Half near q0, half anywhere within a turn or a metre of it.
            let q: Vec<f64> = if k % 2 == 0 {
                random_point(info, &s, &mut rng).q
            } else {
                info.coordinates
                    .iter()
                    .map(|c| {
                        let r = match c.kind {
                            CoordinateKind::Rotation => std::f64::consts::PI,
                            CoordinateKind::Translation => 1.0,
                        };
                        c.initial_position + rng.uniform(-r, r)
                    })
                    .collect()
            };
            model.mass_matrix(&p, &q, &mut mass);
            let scale = max_abs(&mass);
            let mut sym: f64 = 0.0;
            for i in 0..nq {
                for j in 0..i {
                    sym = sym.max((mass[i * nq + j] - mass[j * nq + i]).abs());
                }
            }
            let sym = sym / scale;
            assert!(
                sym <= 1e-14,
                "{}: M not symmetric (relative {sym:e}) at q = {q:?}",
                info.name
            );
            worst_sym = worst_sym.max(sym);
            for (i, path) in paths.iter().enumerate() {
                for j in (0..i).filter(|j| !path.contains(j)) {
                    assert_eq!(
                        mass[i * nq + j],
                        0.0,
                        "{}: M[{i}][{j}] is off the tree {paths:?} at q = {q:?}",
                        info.name
                    );
                }
            }
            let m = DMatrix::from_row_slice(nq, nq, &mass);
            let eig = m.clone().symmetric_eigen().eigenvalues;
            let ratio = eig.min() / eig.max();
            min_ratio = min_ratio.min(ratio);
            let rhs = DMatrix::from_fn(nq, 1, |i, _| rng.uniform(-1.0, 1.0) * (i as f64 + 1.0));
            let expected = m
                .clone()
                .cholesky()
                .unwrap_or_else(|| {
                    panic!("{}: Cholesky of M fails at q = {q:?}: M = {m}", info.name)
                })
                .solve(&rhs);
            let mut general = mass.clone();
            tree_ldl::factor(&mut general, nq, paths).expect("M positive definite");
            model.factor_mass(&mut mass).expect("M positive definite");
            assert_bits(
                &mass,
                &general,
                &format!("{}: factor at q = {q:?}", info.name),
            );
            let mut x = rhs.as_slice().to_vec();
            let mut general_x = x.clone();
            model.solve_mass(&mass, &mut x);
            tree_ldl::solve(&general, nq, paths, &mut general_x, 1);
            assert_bits(
                &x,
                &general_x,
                &format!("{}: solve at q = {q:?}", info.name),
            );
            // Both solves are backward stable: they differ by M's condition number times the
            // rounding.
            let error =
                (DMatrix::from_column_slice(nq, 1, &x) - &expected).amax() / expected.amax();
            assert!(
                error <= 1e-14 / ratio,
                "{}: the tree's solve is {error:e} off nalgebra's at q = {q:?} (condition {:.1e})",
                info.name,
                1.0 / ratio
            );
            worst_solve = worst_solve.max(error);
        }
        println!(
            "{}: {STATES} states, max asymmetry {worst_sym:.1e}, min eigenvalue ratio {min_ratio:.3e}, \
             tree solve {worst_solve:.1e} off nalgebra's, {tree_pairs} of {} couplings on the tree",
            info.name,
            nq * (nq - 1) / 2
        );
    }
}

/// `actual` and `expected` equal bit for bit (NaN included).
fn assert_bits(actual: &[f64], expected: &[f64], what: &str) {
    let differ = actual
        .iter()
        .zip(expected)
        .position(|(a, e)| a.to_bits() != e.to_bits());
    if let Some(i) = differ {
        panic!(
            "{what}: entry {i} is {:e}, the general form's {:e}",
            actual[i], expected[i]
        );
    }
}

/// A mass matrix that is not positive definite (one diagonal entry negated, in turn each) fails
/// at the same pivot in the emitted factorization as in the general one, with the same value
/// left on the diagonal.
#[test]
fn factor_mass_names_the_failing_pivot() {
    for model in MODELS {
        let info = model.info();
        let nq = info.nq();
        let q: Vec<f64> = info
            .coordinates
            .iter()
            .map(|c| c.initial_position)
            .collect();
        let mut mass = vec![0.0; nq * nq];
        model.mass_matrix(&defaults(*model), &q, &mut mass);
        for k in 0..nq {
            let mut broken = mass.clone();
            broken[k * nq + k] = -broken[k * nq + k];
            let mut general = broken.clone();
            let expected = tree_ldl::factor(&mut general, nq, info.mass_paths);
            let failed = model.factor_mass(&mut broken);
            assert!(
                expected.is_err(),
                "{}: M with M[{k}][{k}] negated",
                info.name
            );
            assert_eq!(failed, expected, "{}: M[{k}][{k}] negated", info.name);
            assert_bits(
                &broken,
                &general,
                &format!("{}: M[{k}][{k}] negated", info.name),
            );
        }
    }
}

#[test]
fn dynamics_agrees_with_separate_functions() {
    for (index, model) in MODELS.iter().enumerate() {
        let info = model.info();
        let (nq, p) = (info.nq(), defaults(*model));
        let s = sampling(info);
        let mut rng = Rng::new(200 + index as u64);
        let (mut m1, mut m2) = (vec![0.0; nq * nq], vec![0.0; nq * nq]);
        let (mut k, mut qnc, mut f) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
        let (mut em, mut ef): (f64, f64) = (0.0, 0.0);
        for _ in 0..200 {
            let x = random_point(info, &s, &mut rng);
            model.mass_matrix(&p, &x.q, &mut m1);
            model.bias_forces(&p, &x.q, &x.qd, &mut k);
            model.nonconservative_forces(&p, &x.q, &x.qd, &x.u, &mut qnc);
            model.dynamics(&p, &x.q, &x.qd, &x.u, &mut m2, &mut f);
            let sum: Vec<f64> = k.iter().zip(&qnc).map(|(a, b)| a + b).collect();
            let scale_f = max_abs(&k).max(max_abs(&qnc)).max(1e-300);
            em = em.max(max_abs_diff(&m1, &m2) / max_abs(&m1));
            ef = ef.max(max_abs_diff(&f, &sum) / scale_f);
            assert!(
                em <= 1e-14,
                "{}: dynamics M differs: {em:e} at {x:?}",
                info.name
            );
            assert!(
                ef <= 1e-13,
                "{}: dynamics f differs: {ef:e} at {x:?}",
                info.name
            );
        }
        println!(
            "{}: dynamics vs separate: M {em:.1e}, f {ef:.1e}",
            info.name
        );
    }
}

/// design: the occupant's segment masses (the parameters `m_*` but the belt actuator's
/// `m_actuator`, read from INFO by name) total the 50th percentile occupant's 78 kg within 2 %,
/// and they are what the model uses: at any configuration, also with other masses, the free
/// pelvis translates the whole occupant (M[x_pelvis, x_pelvis] = M[z_pelvis, z_pelvis] = their
/// sum, M[x_pelvis, z_pelvis] = 0) and the retractor slider moves the actuator alone
/// (M[belt_payout, belt_payout] = m_actuator, no coupling to the occupant).
#[test]
fn design_body_masses_total_78_kg() {
    let model = occupant_generated::model("design").expect("a model called design");
    let info = model.info();
    let nq = info.nq();
    let coordinate = |name: &str| {
        info.coordinates
            .iter()
            .position(|c| c.name == name)
            .unwrap_or_else(|| panic!("design has no coordinate {name}"))
    };
    let (x, z, payout) = (
        coordinate("x_pelvis"),
        coordinate("z_pelvis"),
        coordinate("belt_payout"),
    );
    let bodies: Vec<usize> = (0..info.parameters.len())
        .filter(|&i| {
            let name = info.parameters[i].name;
            name.starts_with("m_") && name != "m_actuator"
        })
        .collect();
    let actuator = info
        .parameters
        .iter()
        .position(|p| p.name == "m_actuator")
        .expect("design has a parameter m_actuator");
    let names: Vec<&str> = bodies.iter().map(|&i| info.parameters[i].name).collect();
    assert_eq!(
        names,
        [
            "m_pelvis",
            "m_abdomen",
            "m_thorax",
            "m_neck",
            "m_head",
            "m_arms",
            "m_thighs",
            "m_shanks"
        ],
        "design's segment masses"
    );
    for &i in &bodies {
        assert_eq!(info.parameters[i].unit, "kg");
    }
    let mut p = defaults(model);
    let total: f64 = bodies.iter().map(|&i| p[i]).sum();
    println!(
        "design: segment masses {:?} kg total {total} kg ({:+.2} % of 78 kg), actuator {} kg",
        bodies.iter().map(|&i| p[i]).collect::<Vec<_>>(),
        100.0 * (total / 78.0 - 1.0),
        p[actuator]
    );
    assert!(
        (total - 78.0).abs() <= 0.02 * 78.0,
        "design's segment masses total {total} kg, not 78 kg within 2 %"
    );

    let s = sampling(info);
    let mut rng = Rng::new(300);
    let mut mass = vec![0.0; nq * nq];
    for k in 0..200 {
        // Defaults first, then masses scaled by 0.5 to 1.5 each.
        if k > 0 {
            for &i in bodies.iter().chain([&actuator]) {
                p[i] = info.parameters[i].default * rng.uniform(0.5, 1.5);
            }
        }
        let total: f64 = bodies.iter().map(|&i| p[i]).sum();
        let q = random_point(info, &s, &mut rng).q;
        model.mass_matrix(&p, &q, &mut mass);
        let at = |i: usize, j: usize| mass[i * nq + j];
        let tol = 1e-14 * total;
        assert!(
            (at(x, x) - total).abs() <= tol && (at(z, z) - total).abs() <= tol,
            "M[x, x] = {}, M[z, z] = {} but the segment masses total {total} at q = {q:?}",
            at(x, x),
            at(z, z)
        );
        assert_eq!(at(x, z), 0.0, "M[x_pelvis, z_pelvis] at q = {q:?}");
        assert!(
            (at(payout, payout) - p[actuator]).abs() <= 1e-15,
            "M[belt_payout, belt_payout] = {} but m_actuator = {}",
            at(payout, payout),
            p[actuator]
        );
        for j in (0..nq).filter(|&j| j != payout) {
            assert_eq!(at(payout, j), 0.0, "the actuator couples to coordinate {j}");
        }
    }
}
