use super::*;

/// A 2 × 2 texture: red, green on the top row; blue, white on the bottom row.
fn two_by_two() -> Texture {
    Texture::new(2, 2, vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE]).unwrap()
}

/// A `n × n` black-and-white checkerboard of single texels.
fn checker(n: u32) -> Texture {
    let texels = (0..n * n).map(|i| if (i % n + i / n).is_multiple_of(2) { Vec3::ONE } else { Vec3::ZERO }).collect();
    Texture::new(n, n, texels).unwrap()
}

const NO_DERIVATIVES: [Vec2; 2] = [Vec2::ZERO, Vec2::ZERO];

fn nearest(t: &Texture, wrap: Wrap, u: f32, v: f32) -> Vec3 {
    t.sample(Sampler::NEAREST.with_wrap(wrap), Vec2::new(u, v), NO_DERIVATIVES)
}

fn bilinear(t: &Texture, wrap: Wrap, u: f32, v: f32) -> Vec3 {
    t.sample(Sampler::BILINEAR.with_wrap(wrap), Vec2::new(u, v), NO_DERIVATIVES)
}

#[test]
fn v_grows_upwards_and_row_zero_is_the_top() {
    let t = two_by_two();
    assert_eq!(nearest(&t, Wrap::Clamp, 0.25, 0.75), Vec3::X, "top left");
    assert_eq!(nearest(&t, Wrap::Clamp, 0.75, 0.75), Vec3::Y, "top right");
    assert_eq!(nearest(&t, Wrap::Clamp, 0.25, 0.25), Vec3::Z, "bottom left");
    assert_eq!(nearest(&t, Wrap::Clamp, 0.75, 0.25), Vec3::ONE, "bottom right");
}

#[test]
fn wrap_indices_for_negative_and_huge_coordinates() {
    let n = 4;
    assert_eq!([-1, 4, 5, -5].map(|i| Wrap::Repeat.index(i, n)), [3, 0, 1, 3]);
    assert_eq!([-1, 4, 5, -5].map(|i| Wrap::Clamp.index(i, n)), [0, 3, 3, 0]);
    // Mirror: 0 1 2 3 | 3 2 1 0 | 0 1 ...; and leftwards −1 → 0, −5 → 3, −8 → 0.
    assert_eq!([-1, 4, 5, 8, -5, -8].map(|i| Wrap::Mirror.index(i, n)), [0, 3, 2, 0, 3, 0]);
    let far = i64::from(COORD_LIMIT as i32) + 1;
    for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
        assert!(wrap.index(far, n) < 4 && wrap.index(-far, n) < 4);
    }
}

#[test]
fn coordinates_outside_the_unit_square_follow_the_wrap_mode() {
    let t = two_by_two();
    // u = −0.25 is the right column repeated, the left column clamped, the left mirrored.
    assert_eq!(nearest(&t, Wrap::Repeat, -0.25, 0.75), Vec3::Y);
    assert_eq!(nearest(&t, Wrap::Clamp, -0.25, 0.75), Vec3::X);
    assert_eq!(nearest(&t, Wrap::Mirror, -0.25, 0.75), Vec3::X);
    // u = 1.25: left repeated, right clamped, right mirrored.
    assert_eq!(nearest(&t, Wrap::Repeat, 1.25, 0.75), Vec3::X);
    assert_eq!(nearest(&t, Wrap::Clamp, 1.25, 0.75), Vec3::Y);
    assert_eq!(nearest(&t, Wrap::Mirror, 1.25, 0.75), Vec3::Y);
    // Far away, repeat is periodic.
    assert_eq!(nearest(&t, Wrap::Repeat, 1000.25, -999.25), Vec3::X);
}

#[test]
fn nan_and_infinite_coordinates_give_a_texel_and_never_panic() {
    let t = checker(4);
    let odd = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30, -1e30, f32::MAX, f32::MIN_POSITIVE];
    let huge = [Vec2::splat(f32::INFINITY), Vec2::splat(f32::NAN), Vec2::new(1e30, -1e30)];
    for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
        for filter in [Filter::Nearest, Filter::Bilinear, Filter::Trilinear] {
            for (&u, &v) in odd.iter().zip(odd.iter().rev()) {
                for duv in huge.iter().map(|&d| [d, d]).chain([NO_DERIVATIVES]) {
                    let c = t.sample(Sampler { filter, wrap }, Vec2::new(u, v), duv);
                    assert!(c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= 1.0, "{u} {v} {c}");
                }
            }
        }
    }
}

#[test]
fn bilinear_is_exact_at_texel_centres_and_blends_between_them() {
    let t = two_by_two();
    for (u, v, want) in [(0.25, 0.75, Vec3::X), (0.75, 0.75, Vec3::Y), (0.25, 0.25, Vec3::Z), (0.75, 0.25, Vec3::ONE)] {
        assert_eq!(bilinear(&t, Wrap::Clamp, u, v), want);
    }
    // The middle is the average of the four.
    assert_eq!(bilinear(&t, Wrap::Clamp, 0.5, 0.5), Vec3::new(0.5, 0.5, 0.5));
    // Halfway along the top row: red and green in equal parts.
    assert_eq!(bilinear(&t, Wrap::Clamp, 0.5, 0.75), Vec3::new(0.5, 0.5, 0.0));
    // A quarter of the way from the top-left centre to the right: 3/4 red, 1/4 green.
    assert_eq!(bilinear(&t, Wrap::Clamp, 0.375, 0.75), Vec3::new(0.75, 0.25, 0.0));
    // At the left edge, clamp sees red only; repeat blends in green from the other side.
    assert_eq!(bilinear(&t, Wrap::Clamp, 0.0, 0.75), Vec3::X);
    assert_eq!(bilinear(&t, Wrap::Repeat, 0.0, 0.75), Vec3::new(0.5, 0.5, 0.0));
}

#[test]
fn the_mip_chain_halves_down_to_one_texel_and_averages() {
    let t = checker(8);
    assert_eq!(t.level_count(), 4);
    assert_eq!((0..4).map(|l| t.level_size(l)).collect::<Vec<_>>(), [(8, 8), (4, 4), (2, 2), (1, 1)]);
    // Every 2 × 2 block of a single-texel checker averages to grey.
    assert_eq!(t.texel(1, 3, 2), Vec3::splat(0.5));
    assert_eq!(t.texel(3, 0, 0), Vec3::splat(0.5));
    // Odd and non-square sides: 5 × 2 → 2 × 1 → 1 × 1, every texel counted.
    let texels = (0..10).map(|i| Vec3::splat(i as f32)).collect();
    let t = Texture::new(5, 2, texels).unwrap();
    assert_eq!((0..t.level_count()).map(|l| t.level_size(l)).collect::<Vec<_>>(), [(5, 2), (2, 1), (1, 1)]);
    // Level 1 texel 0 covers columns 0..2 of both rows: (0 + 1 + 5 + 6) / 4.
    assert_eq!(t.texel(1, 0, 0), Vec3::splat(3.0));
    // Texel 1 covers columns 2..5: (2 + 3 + 4 + 7 + 8 + 9) / 6.
    assert_eq!(t.texel(1, 1, 0), Vec3::splat(5.5));
}

#[test]
fn the_level_of_detail_is_log2_of_the_texel_footprint() {
    let t = checker(64);
    let texels = |n: f32| n / 64.0;
    assert_eq!(t.level_of_detail([Vec2::new(texels(1.0), 0.0), Vec2::new(0.0, texels(1.0))]), 0.0);
    assert_eq!(t.level_of_detail([Vec2::new(texels(4.0), 0.0), Vec2::new(0.0, texels(1.0))]), 2.0);
    // The longer derivative counts, whichever axis it is on.
    assert_eq!(t.level_of_detail([Vec2::new(0.0, texels(1.0)), Vec2::new(texels(3.0), texels(4.0))]), 5f32.log2());
    assert!(t.level_of_detail([Vec2::splat(texels(0.25)); 2]) < 0.0, "magnified");
    assert_eq!(t.level_of_detail([Vec2::NAN; 2]), 0.0);
}

#[test]
fn trilinear_blends_the_two_nearest_levels() {
    // 2 × 2 → 1 × 1: level 0 is a gradient, level 1 its average.
    let t = two_by_two();
    let uv = Vec2::new(0.25, 0.75);
    let (level0, level1) = (Vec3::X, Vec3::new(0.5, 0.5, 0.5));
    assert_eq!(t.sample_trilinear(Wrap::Clamp, uv, -3.0), level0, "magnified: level 0");
    assert_eq!(t.sample_trilinear(Wrap::Clamp, uv, 0.0), level0);
    assert_eq!(t.sample_trilinear(Wrap::Clamp, uv, 0.25), level0.lerp(level1, 0.25));
    assert_eq!(t.sample_trilinear(Wrap::Clamp, uv, 1.0), level1);
    assert_eq!(t.sample_trilinear(Wrap::Clamp, uv, 9.0), level1, "past the chain: the last level");
    // Through `sample`: one pixel spans two texels, so lod = 1.
    let duv = [Vec2::new(1.0, 0.0), Vec2::ZERO];
    assert_eq!(t.sample(Sampler::TRILINEAR.with_wrap(Wrap::Clamp), uv, duv), level1);
}

#[test]
fn a_minified_checker_is_grey_with_mipmaps_and_black_or_white_without() {
    let t = checker(256);
    // Eight texels per pixel.
    let duv = [Vec2::new(8.0 / 256.0, 0.0), Vec2::new(0.0, 8.0 / 256.0)];
    for i in 0..32 {
        let uv = Vec2::new(i as f32 / 32.0 + 0.001, 0.3);
        let mip = t.sample(Sampler::TRILINEAR, uv, duv);
        assert!((mip - Vec3::splat(0.5)).abs().max_element() < 1e-6, "{mip}");
        let n = t.sample(Sampler::NEAREST, uv, duv);
        assert!(n == Vec3::ZERO || n == Vec3::ONE);
    }
}

#[test]
fn eight_bit_data_is_divided_by_255_or_srgb_decoded() {
    let t = Texture::from_rgb8(1, 1, &[0, 128, 255], Encoding::Linear).unwrap();
    assert_eq!(t.texel(0, 0, 0), Vec3::new(0.0, 128.0 / 255.0, 1.0));
    let s = Texture::from_rgb8(1, 1, &[0, 188, 255], Encoding::Srgb).unwrap();
    assert!((s.texel(0, 0, 0) - Vec3::new(0.0, 0.5, 1.0)).abs().max_element() < 3e-3);
}

#[test]
fn empty_oversized_and_short_textures_are_refused() {
    assert_eq!(Texture::new(0, 0, vec![]), Err(TextureError::Size { width: 0, height: 0 }));
    assert_eq!(Texture::from_rgb8(0, 5, &[], Encoding::Linear), Err(TextureError::Size { width: 0, height: 5 }));
    let big = MAX_TEXTURE_SIZE + 1;
    assert_eq!(Texture::new(big, 1, vec![]), Err(TextureError::Size { width: big, height: 1 }));
    let short = Texture::from_rgb8(2, 1, &[1, 2, 3], Encoding::Linear);
    assert_eq!(short, Err(TextureError::DataLength { width: 2, height: 1, expected: 6, got: 3 }));
}

/// `n × n` texels in vertical stripes one texel wide: white in even columns, black in odd.
fn stripes(n: u32) -> Texture {
    let texels = (0..n * n).map(|i| if (i % n).is_multiple_of(2) { Vec3::ONE } else { Vec3::ZERO }).collect();
    Texture::new(n, n, texels).unwrap()
}

#[test]
fn anisotropic_filtering_is_sharp_across_a_footprint_that_trilinear_blurs() {
    let t = stripes(64);
    // A white column's centre, with a footprint a quarter texel across the stripes and eight
    // texels along them: trilinear takes the level of the long side (8 × 8 texels, grey).
    let uv = Vec2::new(10.5 / 64.0, 0.5);
    let duv = [Vec2::new(0.25 / 64.0, 0.0), Vec2::new(0.0, 8.0 / 64.0)];
    let trilinear = t.sample(Sampler::TRILINEAR, uv, duv);
    let anisotropic = t.sample(Sampler::ANISOTROPIC, uv, duv);
    assert!((trilinear - Vec3::splat(0.5)).abs().max_element() < 1e-6, "trilinear {trilinear}");
    assert!((anisotropic - Vec3::ONE).abs().max_element() < 1e-6, "anisotropic {anisotropic}");
    // The same footprint turned across the stripes averages them, as it should.
    let across = [Vec2::new(8.0 / 64.0, 0.0), Vec2::new(0.0, 0.25 / 64.0)];
    let grey = t.sample(Sampler::ANISOTROPIC, uv, across);
    assert!((grey - Vec3::splat(0.5)).abs().max_element() < 0.05, "across the stripes {grey}");
}

#[test]
fn anisotropic_is_trilinear_for_square_or_broken_footprints() {
    let t = checker(16);
    let uv = Vec2::new(0.3, 0.6);
    let square = [Vec2::new(2.0 / 16.0, 0.0), Vec2::new(0.0, 2.0 / 16.0)];
    assert_eq!(t.sample(Sampler::ANISOTROPIC, uv, square), t.sample(Sampler::TRILINEAR, uv, square));
    for broken in [NO_DERIVATIVES, [Vec2::splat(f32::NAN), Vec2::X], [Vec2::splat(f32::INFINITY), Vec2::ZERO]] {
        let c = t.sample(Sampler::ANISOTROPIC, uv, broken);
        assert_eq!(c, t.sample(Sampler::TRILINEAR, uv, broken), "{broken:?}");
    }
}
