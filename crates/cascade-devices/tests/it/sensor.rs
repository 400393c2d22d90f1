//! The sensor model against its definition: noise statistics within their confidence bounds,
//! bias, quantization and delay exact, streams independent and repeatable.

use cascade_core::Vec3;
use cascade_devices::delay::DelayLine;
use cascade_devices::sensor::{Channel, NoiseStream, Sensor, MAX_DELAY_SAMPLES};
use cascade_devices::DeviceError;

const H: f64 = 1e-3;

fn sensor(channels: [Channel; 3], delay: u32) -> Sensor {
    Sensor::new("test", channels, delay).expect("valid sensor")
}

fn noisy(density: f64) -> Channel {
    Channel {
        noise_density: density,
        ..Channel::EXACT
    }
}

/// Over n samples of white noise with density N at period h, the sample mean is within
/// 5 standard errors (σ/√n) of 0 and the sample variance within 5 standard errors
/// (σ²√(2/(n−1))) of σ² = N²/h: each bound fails by chance with probability below 10⁻⁶.
#[test]
fn noise_has_the_stated_density() {
    let n = 200_000;
    let densities = [1e-3, 0.02, 3.0];
    let s = sensor(densities.map(noisy), 0);
    let mut st = s.start(7, 0, H);
    let truth = Vec3::new(0.1, -2.0, 5.0);
    let (mut sum, mut sum2) = ([0.0; 3], [0.0; 3]);
    for _ in 0..n {
        let m = s.measure(&mut st, &truth);
        for i in 0..3 {
            let e = m[i] - truth[i];
            sum[i] += e;
            sum2[i] += e * e;
        }
    }
    for i in 0..3 {
        let sigma = densities[i] / H.sqrt();
        assert_eq!(st.standard_deviations()[i], sigma);
        let mean = sum[i] / n as f64;
        let var = (sum2[i] - n as f64 * mean * mean) / (n - 1) as f64;
        assert!(
            mean.abs() < 5.0 * sigma / (n as f64).sqrt(),
            "channel {i}: mean {mean}"
        );
        let se = sigma * sigma * (2.0 / (n - 1) as f64).sqrt();
        assert!(
            (var - sigma * sigma).abs() < 5.0 * se,
            "channel {i}: variance {var} vs {}",
            sigma * sigma
        );
    }
}

/// Successive noise samples are uncorrelated: the lag-1 autocorrelation is within 5/√n of 0.
#[test]
fn noise_is_white() {
    let n = 100_000;
    let s = sensor([noisy(0.01), Channel::EXACT, Channel::EXACT], 0);
    let mut st = s.start(11, 0, H);
    let e: Vec<f64> = (0..n)
        .map(|_| s.measure(&mut st, &Vec3::zeros())[0])
        .collect();
    let var: f64 = e.iter().map(|x| x * x).sum::<f64>() / n as f64;
    let lag1: f64 = e.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n - 1) as f64;
    assert!(
        (lag1 / var).abs() < 5.0 / (n as f64).sqrt(),
        "ρ₁ = {}",
        lag1 / var
    );
}

#[test]
fn bias_and_quantization_are_exact() {
    let s = sensor(
        [
            Channel {
                bias: 0.25,
                ..Channel::EXACT
            },
            Channel {
                quantum: 0.5,
                ..Channel::EXACT
            },
            Channel {
                bias: 0.1,
                quantum: 0.25,
                ..Channel::EXACT
            },
        ],
        0,
    );
    let mut st = s.start(0, 0, H);
    for k in 0..1000 {
        let x = Vec3::new(
            k as f64 * 0.013,
            -(k as f64) * 0.0071,
            (k as f64 * 0.37).sin(),
        );
        let m = s.measure(&mut st, &x);
        assert_eq!(m[0], x[0] + 0.25);
        assert_eq!(m[1], (x[1] / 0.5).round() * 0.5);
        assert!((m[1] - x[1]).abs() <= 0.25);
        assert_eq!(m[2], ((x[2] + 0.1) / 0.25).round() * 0.25);
    }
}

/// A delay of d samples returns the truth of d samples ago (the first value until then).
#[test]
fn delay_is_exact() {
    for d in [0u32, 1, 3, 17] {
        let s = sensor([Channel::EXACT; 3], d);
        let mut st = s.start(0, 0, H);
        let truth = |k: usize| Vec3::new(k as f64, 2.0 * k as f64, -(k as f64));
        for k in 0..100 {
            let m = s.measure(&mut st, &truth(k));
            assert_eq!(m, truth(k.saturating_sub(d as usize)), "d = {d}, k = {k}");
        }
    }
}

#[test]
fn delay_line_returns_what_went_in_d_pushes_ago() {
    let mut line = DelayLine::new(4);
    assert_eq!(line.delay(), 4);
    let out: Vec<u32> = (10..20).map(|x| line.push(x)).collect();
    assert_eq!(out, [10, 10, 10, 10, 10, 11, 12, 13, 14, 15]);
}

/// Same seed and stream: the same bits; another stream or seed: other numbers; and noise on
/// one channel does not move another's.
#[test]
fn streams_are_repeatable_and_independent() {
    let draw = |seed, stream| {
        let mut s = NoiseStream::new(seed, stream);
        (0..64)
            .map(|_| s.standard_normal().to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(draw(3, 0), draw(3, 0));
    assert_ne!(draw(3, 0), draw(3, 1));
    assert_ne!(draw(3, 0), draw(4, 0));

    let run = |channels: [Channel; 3]| {
        let s = sensor(channels, 0);
        let mut st = s.start(5, 0, H);
        (0..500)
            .map(|_| s.measure(&mut st, &Vec3::zeros()))
            .collect::<Vec<_>>()
    };
    let one = run([noisy(0.01), noisy(0.02), Channel::EXACT]);
    let two = run([noisy(0.01), noisy(0.02), noisy(0.5)]);
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(
            (a[0].to_bits(), a[1].to_bits()),
            (b[0].to_bits(), b[1].to_bits())
        );
    }
}

/// The stream is portable: ChaCha8 from `seed_from_u64(0)`, stream 0, through the polar method
/// with `libm`'s logarithm, gives these numbers on every platform. A change of either crate that moves them
/// moves every noisy run, and must be a deliberate one.
#[test]
fn stream_zero_is_pinned() {
    let mut s = NoiseStream::new(0, 0);
    let first: Vec<f64> = (0..3).map(|_| s.standard_normal()).collect();
    assert_eq!(first, PINNED);
}

const PINNED: [f64; 3] = [1.8292917361848129, -0.2981656722854821, 0.15428794576771623];

#[test]
fn exact_sensor_is_the_truth() {
    assert!(Sensor::EXACT.is_exact());
    assert!(Sensor::default().is_exact());
    let mut st = Sensor::EXACT.start(1, 0, H);
    let x = Vec3::new(0.1, 0.2, 0.3);
    assert_eq!(Sensor::EXACT.measure(&mut st, &x), x);
    assert!(!sensor([Channel::EXACT; 3], 1).is_exact());
}

#[test]
fn invalid_parameters_are_named() {
    let cases: [(Channel, u32, &str); 6] = [
        (noisy(-1.0), 0, "test channel 1 noise density"),
        (noisy(f64::NAN), 0, "test channel 1 noise density"),
        (
            Channel {
                bias: f64::INFINITY,
                ..Channel::EXACT
            },
            0,
            "test channel 1 bias",
        ),
        (
            Channel {
                quantum: -0.1,
                ..Channel::EXACT
            },
            0,
            "test channel 1 quantum",
        ),
        (
            Channel {
                quantum: f64::NAN,
                ..Channel::EXACT
            },
            0,
            "test channel 1 quantum",
        ),
        (Channel::EXACT, MAX_DELAY_SAMPLES + 1, "test delay"),
    ];
    for (c, d, name) in cases {
        let err = Sensor::new("test", [Channel::EXACT, c, Channel::EXACT], d).unwrap_err();
        let DeviceError::Parameter { name: got, .. } = &err else {
            panic!("unexpected error {err}");
        };
        assert_eq!(got, name);
        assert!(err.to_string().starts_with(name), "{err}");
    }
}
