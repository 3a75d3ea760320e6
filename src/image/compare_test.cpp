#include "image/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "image/ssim.h"

namespace smear::image {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Image Constant(int w, int h, std::vector<std::string> channels, float value) {
    Image image = MakeImage(w, h, std::move(channels));
    std::fill(image.pixels.begin(), image.pixels.end(), value);
    return image;
}

float& At(Image& image, int x, int y, int c) {
    return image.pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                         static_cast<std::size_t>(x)) *
                            image.channels.size() +
                        static_cast<std::size_t>(c)];
}

CompareOptions Options(Thresholds t = {}) {
    CompareOptions o;
    o.thresholds = t;
    return o;
}

TEST(ExitCode, MatchesIdiff) {
    const struct {
        Status status;
        int code;
    } cases[] = {{Status::Pass, 0},
                 {Status::Warn, 1},
                 {Status::Fail, 2},
                 {Status::Mismatch, 3},
                 {Status::FileError, 4}};
    for (const auto& c : cases) EXPECT_EQ(ExitCode(c.status), c.code) << StatusName(c.status);
    EXPECT_EQ(Worse(Status::Warn, Status::Fail), Status::Fail);
    EXPECT_EQ(Worse(Status::FileError, Status::Pass), Status::FileError);
}

TEST(Compare, IdenticalImagesPassWithZeroError) {
    const std::vector<std::vector<std::string>> channel_sets = {
        {"Y"}, {"R", "G", "B"}, {"R", "G", "B", "A"}, {"diffuse.R", "Z"}};
    std::mt19937_64 rng(1234);
    std::uniform_real_distribution<float> u(-2.0f, 5.0f);
    for (const auto& channels : channel_sets) {
        Image ref = MakeImage(13, 7, channels);
        for (float& v : ref.pixels) v = u(rng);
        const CompareResult r = Compare(ref, ref, Options());
        EXPECT_EQ(r.status, Status::Pass) << channels.size();
        EXPECT_EQ(r.overall.max_error, 0.0);
        EXPECT_EQ(r.overall.rms_error, 0.0);
        EXPECT_EQ(r.overall.psnr, kInf);
        EXPECT_EQ(r.overall.fail_count, 0);
        EXPECT_EQ(r.channels.size(), channels.size());
        EXPECT_TRUE(r.reasons.empty());
    }
}

TEST(Compare, StatisticsMatchHandComputedValues) {
    // 2x2, two channels. Errors by hand:
    //   Y: |0-0.1|=0.1, 0, |1-0.7|=0.3, 0   Z: 0, 0, 0, |2-2.5|=0.5
    Image ref = MakeImage(2, 2, {"Y", "Z"});
    Image test = MakeImage(2, 2, {"Y", "Z"});
    const float ref_y[] = {0.0f, 0.5f, 1.0f, 0.25f}, test_y[] = {0.1f, 0.5f, 0.7f, 0.25f};
    const float ref_z[] = {1.0f, 1.0f, 1.0f, 2.0f}, test_z[] = {1.0f, 1.0f, 1.0f, 2.5f};
    for (int i = 0; i < 4; ++i) {
        At(ref, i % 2, i / 2, 0) = ref_y[i];
        At(test, i % 2, i / 2, 0) = test_y[i];
        At(ref, i % 2, i / 2, 1) = ref_z[i];
        At(test, i % 2, i / 2, 1) = test_z[i];
    }
    const CompareResult r = Compare(ref, test, Options());
    // 0.1f and 0.7f are not exact in float: inputs carry ~3e-8 rounding.
    constexpr double kTol = 1e-7;
    const ChannelStats& y = r.channels[0];
    EXPECT_NEAR(y.stats.mean_error, 0.4 / 4, kTol);
    EXPECT_NEAR(y.stats.rms_error, std::sqrt((0.01 + 0.09) / 4), kTol);
    EXPECT_NEAR(y.stats.psnr, 20 * std::log10(1 / std::sqrt(0.025)),
                1e-5);  // d(psnr) = 8.7 d(rms)/rms
    EXPECT_NEAR(y.stats.max_error, 0.3, kTol);
    EXPECT_EQ(y.stats.max_at.x, 0);
    EXPECT_EQ(y.stats.max_at.y, 1);
    EXPECT_EQ(y.stats.fail_count, 2);
    EXPECT_DOUBLE_EQ(y.stats.fail_percent, 50.0);
    // Overall over 8 values: sum 0.9, sum of squares 0.35.
    EXPECT_NEAR(r.overall.mean_error, 0.9 / 8, kTol);
    EXPECT_NEAR(r.overall.rms_error, std::sqrt(0.35 / 8), kTol);
    EXPECT_NEAR(r.overall.max_error, 0.5, kTol);
    EXPECT_EQ(r.overall.max_at.channel, "Z");
    EXPECT_EQ(r.overall.max_at.x, 1);
    EXPECT_EQ(r.overall.max_at.y, 1);
    EXPECT_DOUBLE_EQ(r.overall.ref_at_max, 2.0);
    EXPECT_DOUBLE_EQ(r.overall.test_at_max, 2.5);
    // Pixels (0,0), (0,1), (1,1) have an error: idiff counts pixels.
    EXPECT_EQ(r.overall.fail_count, 3);
    EXPECT_DOUBLE_EQ(r.overall.fail_percent, 75.0);
    // relative error at (1,1) Z: 0.5 / 2.25; at (0,0) Y: 0.1/0.05 = 2, the largest.
    EXPECT_NEAR(r.overall.max_relative_error, 2.0, 1e-6);
    EXPECT_EQ(r.status, Status::Fail);
}

TEST(Compare, SinglePixelAboveHardFailFails) {
    const struct {
        float delta;
        Status expected;
    } cases[] = {
        {0.05f, Status::Pass},  // within fail (0.1) and one pixel of 100 = 1% allowed
        {0.2f, Status::Pass},   // over fail but still 1 pixel <= 1%; below hardfail 0.5
        {0.6f, Status::Fail},   // over hardfail: fails whatever the percentage
    };
    for (const auto& c : cases) {
        const Image ref = Constant(10, 10, {"R", "G", "B"}, 0.5f);
        Image test = ref;
        At(test, 3, 7, 1) += c.delta;
        Thresholds t;
        t.fail = 0.1;
        t.fail_percent = 1.0;
        t.warn = 0.1;
        t.warn_percent = 1.0;
        t.hard_fail = 0.5;
        const CompareResult r = Compare(ref, test, Options(t));
        EXPECT_EQ(r.status, c.expected) << c.delta;
        EXPECT_EQ(r.overall.max_at.x, 3);
        EXPECT_EQ(r.overall.max_at.y, 7);
        EXPECT_EQ(r.overall.max_at.channel, "G");
    }
}

TEST(Compare, PercentThresholdsAtAndOverTheBoundary) {
    // 10x10 = 100 pixels; "more than percent %" fails, exactly percent % does not.
    const struct {
        int bad_pixels;
        double fail_percent;
        double warn_percent;
        Status expected;
    } cases[] = {
        {0, 0.0, 0.0, Status::Pass},    {1, 0.0, 0.0, Status::Fail},
        {2, 2.0, 2.0, Status::Pass},    {3, 2.0, 2.0, Status::Fail},
        {3, 5.0, 2.0, Status::Warn},    {3, 5.0, 3.0, Status::Pass},
        {100, 99.0, 0.0, Status::Fail}, {100, 100.0, 100.0, Status::Pass},
    };
    for (const auto& c : cases) {
        const Image ref = Constant(10, 10, {"R", "G"}, 1.0f);
        Image test = ref;
        // Both channels of a bad pixel differ: still one pixel.
        for (int i = 0; i < c.bad_pixels; ++i) {
            At(test, i % 10, i / 10, 0) += 0.01f;
            At(test, i % 10, i / 10, 1) += 0.01f;
        }
        Thresholds t;
        t.fail = 1e-3;
        t.warn = 1e-3;
        t.fail_percent = c.fail_percent;
        t.warn_percent = c.warn_percent;
        const CompareResult r = Compare(ref, test, Options(t));
        EXPECT_EQ(r.status, c.expected)
            << c.bad_pixels << " bad, fail% " << c.fail_percent << " warn% " << c.warn_percent;
        EXPECT_EQ(r.overall.fail_count, c.bad_pixels);
        EXPECT_EQ(r.channels[0].stats.fail_count, c.bad_pixels);
    }
}

TEST(Compare, RelativeModeUsesMeanMagnitude) {
    const struct {
        float ref, test;
        bool relative;
        double fail;
        Status expected;
    } cases[] = {
        // |100-101| / 100.5 = 0.00995 < 0.01
        {100.0f, 101.0f, true, 0.01, Status::Pass},
        {100.0f, 101.0f, false, 0.01, Status::Fail},
        // |0.001-0.002| / 0.0015 = 0.667: tiny absolute, huge relative
        {0.001f, 0.002f, true, 0.5, Status::Fail},
        {0.001f, 0.002f, false, 0.5, Status::Pass},
        // both zero: relative error 0, not 0/0
        {0.0f, 0.0f, true, 1e-6, Status::Pass},
        // sign flip: |1-(-1)| / 1 = 2
        {1.0f, -1.0f, true, 1.99, Status::Fail},
        {1.0f, -1.0f, true, 2.01, Status::Pass},
    };
    for (const auto& c : cases) {
        Thresholds t;
        t.relative = c.relative;
        t.fail = c.fail;
        t.warn = c.fail;
        const CompareResult r =
            Compare(Constant(4, 4, {"Y"}, c.ref), Constant(4, 4, {"Y"}, c.test), Options(t));
        EXPECT_EQ(r.status, c.expected) << c.ref << " vs " << c.test << " rel " << c.relative;
    }
}

TEST(Compare, NonFiniteValuesInTestFail) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const struct {
        float ref_value, test_value;
        Status expected;
        std::int64_t test_nan, test_inf, ref_nan;
    } cases[] = {
        {0.5f, nan, Status::Fail, 1, 0, 0},
        {0.5f, inf, Status::Fail, 0, 1, 0},
        {0.5f, -inf, Status::Fail, 0, 1, 0},
        {nan, nan, Status::Fail, 1, 0, 1},   // any NaN in TEST fails, even where REF agrees
        {nan, 0.5f, Status::Pass, 0, 0, 1},  // REF's NaN is counted, not gated
    };
    for (const auto& c : cases) {
        const Image ref = [&] {
            Image i = Constant(5, 5, {"R", "G"}, 0.5f);
            At(i, 2, 3, 1) = c.ref_value;
            return i;
        }();
        Image test = Constant(5, 5, {"R", "G"}, 0.5f);
        At(test, 2, 3, 1) = c.test_value;
        Thresholds t;
        t.fail = t.warn = t.hard_fail = 1e30;  // only the NaN/Inf rule can fail
        t.fail_percent = t.warn_percent = 100;
        const CompareResult r = Compare(ref, test, Options(t));
        EXPECT_EQ(r.status, c.expected) << c.ref_value << " vs " << c.test_value;
        EXPECT_EQ(r.overall.test_nan, c.test_nan);
        EXPECT_EQ(r.overall.test_inf, c.test_inf);
        EXPECT_EQ(r.overall.ref_nan, c.ref_nan);
        EXPECT_EQ(r.channels[1].stats.test_nan, c.test_nan);
        EXPECT_EQ(r.overall.values, 49);  // the non-finite value is left out
        EXPECT_TRUE(std::isfinite(r.overall.rms_error));
        if (c.test_nan + c.test_inf > 0) {
            EXPECT_EQ(r.overall.first_test_nonfinite.x, 2);
            EXPECT_EQ(r.overall.first_test_nonfinite.y, 3);
            EXPECT_EQ(r.overall.first_test_nonfinite.channel, "G");
        }
    }
}

TEST(Compare, MismatchesAreReported) {
    const struct {
        const char* name;
        Image ref, test;
        std::vector<std::string> requested;
    } cases[] = {
        {"size", Constant(4, 4, {"R"}, 0), Constant(4, 5, {"R"}, 0), {}},
        {"no common channel", Constant(4, 4, {"R", "G"}, 0), Constant(4, 4, {"Y"}, 0), {}},
        {"requested channel missing",
         Constant(4, 4, {"R", "G"}, 0),
         Constant(4, 4, {"R"}, 0),
         {"R", "G"}},
        {"only variance in common",
         Constant(4, 4, {"R.variance"}, 0),
         Constant(4, 4, {"R.variance", "G"}, 0),
         {}},
    };
    for (const auto& c : cases) {
        const CompareResult r = Compare(c.ref, c.test, [&] {
            CompareOptions o;
            o.channels = c.requested;
            return o;
        }());
        EXPECT_EQ(r.status, Status::Mismatch) << c.name;
        EXPECT_EQ(ExitCode(r.status), 3) << c.name;
        ASSERT_FALSE(r.reasons.empty()) << c.name;
    }
}

TEST(Compare, OnlySharedChannelsAreComparedAndTheRestListed) {
    const CompareResult r = Compare(Constant(4, 4, {"R", "G", "B", "A"}, 0.5f),
                                    Constant(4, 4, {"R", "G", "B", "Z"}, 0.5f), Options());
    EXPECT_EQ(r.status, Status::Pass);
    ASSERT_EQ(r.channels.size(), 3u);
    EXPECT_EQ(r.ref_only_channels, std::vector<std::string>{"A"});
    EXPECT_EQ(r.test_only_channels, std::vector<std::string>{"Z"});

    CompareOptions picked;
    picked.channels = {"B", "R"};
    const CompareResult p = Compare(Constant(4, 4, {"R", "G", "B"}, 0.5f),
                                    Constant(4, 4, {"B", "G", "R"}, 0.5f), picked);
    ASSERT_EQ(p.channels.size(), 2u);
    EXPECT_EQ(p.channels[0].name, "B");
    EXPECT_EQ(p.channels[1].name, "R");
}

TEST(MatchParts, ByNameThenIndex) {
    auto parts = [](std::vector<std::string> names) {
        std::vector<Image> v;
        for (auto& n : names) {
            Image i = Constant(1, 1, {"R"}, 0);
            i.part_name = n;
            v.push_back(i);
        }
        return v;
    };
    using Pairs = std::vector<std::pair<int, int>>;
    const struct {
        std::vector<std::string> ref, test;
        Pairs expected;
    } cases[] = {
        {{"beauty"}, {"other"}, {{0, 0}}},  // single part on both sides: always matched
        {{"beauty", "depth"}, {"depth", "beauty"}, {{0, 1}, {1, 0}}},
        {{"beauty", "depth"}, {"beauty"}, {{0, 0}}},
        {{"", ""}, {"", "", ""}, {{0, 0}, {1, 1}}},
        {{"a", "b"}, {"c", "d"}, {}},  // named and different: nothing in common
    };
    for (const auto& c : cases) EXPECT_EQ(MatchParts(parts(c.ref), parts(c.test)), c.expected);

    const FileCompareResult none = CompareFiles(parts({"a", "b"}), parts({"c", "d"}), {});
    EXPECT_EQ(none.status, Status::Mismatch);
    const FileCompareResult some = CompareFiles(parts({"a", "b"}), parts({"b"}), {});
    EXPECT_EQ(some.status, Status::Pass);
    EXPECT_EQ(some.ref_only_parts, std::vector<std::string>{"\"a\""});
}

// Noise-aware test fixtures: a render of mean `mean` whose pixel-mean estimate
// has standard deviation `sigma`, with its variance channels.
Image NoisyRender(int w, int h, double mean, double sigma, std::mt19937_64& rng,
                  bool with_variance = true) {
    std::vector<std::string> channels = {"R", "G", "B"};
    if (with_variance)
        for (const char* c : {"R", "G", "B"}) channels.push_back(std::string(c) + ".variance");
    Image image = MakeImage(w, h, channels);
    std::normal_distribution<double> noise(0.0, sigma);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                At(image, x, y, c) = static_cast<float>(mean + noise(rng));
                if (with_variance) At(image, x, y, c + 3) = static_cast<float>(sigma * sigma);
            }
    return image;
}

TEST(NoiseAware, UnbiasedPassesAndOnePercentBiasFailsDespiteSimilarRmse) {
    std::mt19937_64 rng(20240601);
    constexpr double kMean = 0.5, kSigma = 0.02;
    const Image ref = NoisyRender(64, 64, kMean, kSigma, rng);
    const Image unbiased = NoisyRender(64, 64, kMean, kSigma, rng);
    const Image biased = NoisyRender(64, 64, kMean * 1.01, kSigma, rng);

    const CompareResult u = Compare(ref, unbiased, Options());
    EXPECT_TRUE(u.noise.performed);  // automatic: REF has variance channels
    EXPECT_EQ(u.noise.variance_source, "ref+test");
    EXPECT_EQ(u.status, Status::Pass) << (u.reasons.empty() ? "" : u.reasons[0]);
    EXPECT_EQ(u.noise.pixel_tests, 64 * 64 * 3);
    EXPECT_EQ(u.noise.mean_tests, 3);
    // Sidak level for alpha 0.01 over 12291 tests: 1-(0.99)^(1/12291) = 8.177e-7.
    EXPECT_NEAR(u.noise.sidak_level, 8.177e-7, 1e-9);

    const CompareResult b = Compare(ref, biased, Options());
    EXPECT_EQ(b.status, Status::Fail);
    EXPECT_FALSE(b.noise.passed);
    // The bias (0.005) is a quarter of one pixel's noise: RMSE barely moves
    // (sqrt(0.005^2 + 2 * 0.02^2) / sqrt(2 * 0.02^2) = 1.0078), and no single
    // pixel is significant; only the per-channel mean test sees it.
    EXPECT_LT(b.overall.rms_error, 1.03 * u.overall.rms_error);
    EXPECT_LT(b.overall.rms_error, 0.03);
    EXPECT_EQ(b.noise.min_p_at.x, -1);
    EXPECT_EQ(b.noise.significant, 3);  // the three mean tests
    // Expected mean z: 4096 * 0.005 / sqrt(4096 * 8e-4) = 11.3, sampling spread ~1.
    for (const ChannelStats& ch : b.channels) EXPECT_NEAR(ch.mean_z, 11.3, 4.0) << ch.name;

    // The same pair with thresholds instead: the noise alone fails at 1e-6.
    CompareOptions off;
    off.noise = NoiseMode::Off;
    EXPECT_EQ(Compare(ref, unbiased, off).status, Status::Fail);
}

TEST(NoiseAware, LocalErrorFailsAPixelTest) {
    std::mt19937_64 rng(99);
    const Image ref = NoisyRender(32, 32, 0.3, 0.01, rng);
    Image test = NoisyRender(32, 32, 0.3, 0.01, rng);
    At(test, 5, 9, 2) += 0.2f;  // a firefly: 14 sigma of the combined noise (0.0141)
    const CompareResult r = Compare(ref, test, Options());
    EXPECT_EQ(r.status, Status::Fail);
    EXPECT_EQ(r.noise.min_p_at.x, 5);
    EXPECT_EQ(r.noise.min_p_at.y, 9);
    EXPECT_EQ(r.noise.min_p_at.channel, "B");
}

TEST(NoiseAware, TestVarianceFromSppWhenTestHasNoVarianceChannels) {
    std::mt19937_64 rng(7);
    // REF at 1024 spp, TEST at 16 spp: TEST's mean has 64x REF's variance.
    constexpr double kRefSigma = 0.002, kTestSigma = kRefSigma * 8;
    Image ref = NoisyRender(48, 48, 0.4, kRefSigma, rng);
    ref.attributes["spp"] = "1024";
    Image test = NoisyRender(48, 48, 0.4, kTestSigma, rng, /*with_variance=*/false);
    test.attributes["spp"] = "16";
    const CompareResult r = Compare(ref, test, Options());
    EXPECT_EQ(r.noise.variance_source, "ref*spp");
    EXPECT_EQ(r.status, Status::Pass) << (r.reasons.empty() ? "" : r.reasons[0]);
    // Without spp the equal-count assumption underestimates TEST's noise 64x.
    test.attributes.erase("spp");
    const CompareResult assumed = Compare(ref, test, Options());
    EXPECT_EQ(assumed.noise.variance_source, "ref (equal spp assumed)");
    EXPECT_EQ(assumed.status, Status::Fail);
}

TEST(NoiseAware, ZeroVarianceIsWeighedAgainstTheStoragePrecision) {
    // 64 pixels of 0.5 with no noise: the tolerance is 1e-6 + 1e-3 * 0.5 =
    // 5.01e-4, added to the variance, and the Sidak level of alpha 0.01 over
    // 64 pixel tests is |z| > 3.78 (no mean test: every value is noiseless).
    const struct {
        float delta;          // added to TEST at (4, 4)
        float test_variance;  // TEST's variance at (4, 4); REF's is 0
        Status expected;
        std::int64_t beyond_precision;
    } cases[] = {
        {0.0f, 0.0f, Status::Pass, 0},
        {0.0004f, 0.0f, Status::Pass, 0},  // z = 0.8: half-float rounding
        {0.0015f, 0.0f, Status::Pass, 1},  // z = 3.0: within a few tolerances
        {0.0025f, 0.0f, Status::Fail, 1},  // z = 5.0: a noiseless value moved
        // REF's samples all agreed, TEST's nearly all (variance 1e-8, below
        // the tolerance squared 2.5e-7): z = 0.001 / sqrt(2.6e-7) = 1.96.
        {0.001f, 1e-8f, Status::Pass, 1},
        {0.01f, 1e-8f, Status::Fail, 1},  // z = 19.6
    };
    for (const auto& c : cases) {
        Image ref = Constant(8, 8, {"R", "R.variance"}, 0.0f);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) At(ref, x, y, 0) = 0.5f;
        Image test = ref;
        At(test, 4, 4, 0) += c.delta;
        At(test, 4, 4, 1) = c.test_variance;
        const CompareResult r = Compare(ref, test, Options());
        EXPECT_TRUE(r.noise.performed);
        EXPECT_EQ(r.noise.zero_variance_values, 64);
        EXPECT_EQ(r.noise.zero_variance_failures, c.beyond_precision) << c.delta;
        EXPECT_EQ(r.status, c.expected) << c.delta;
    }
}

TEST(NoiseAware, ModesAndBadVariance) {
    const Image plain = Constant(4, 4, {"R"}, 0.5f);
    CompareOptions on;
    on.noise = NoiseMode::On;
    EXPECT_EQ(Compare(plain, plain, on).status, Status::Mismatch);
    EXPECT_FALSE(Compare(plain, plain, Options()).noise.performed);

    Image negative = Constant(4, 4, {"R", "R.variance"}, 0.5f);
    At(negative, 1, 2, 1) = -1.0f;
    const CompareResult r = Compare(negative, negative, Options());
    EXPECT_EQ(r.status, Status::FileError);
    EXPECT_NE(r.reasons[0].find("(1, 2)"), std::string::npos) << r.reasons[0];

    // Channels without a variance channel are skipped by default and
    // threshold-tested when named.
    Image ref = Constant(4, 4, {"R", "A", "R.variance"}, 0.5f);
    Image test = ref;
    At(test, 0, 0, 1) = 0.6f;  // alpha differs, no A.variance
    const CompareResult skipped = Compare(ref, test, Options());
    EXPECT_EQ(skipped.status, Status::Pass);
    EXPECT_EQ(skipped.no_variance_channels, std::vector<std::string>{"A"});
    ASSERT_EQ(skipped.channels.size(), 1u);
    CompareOptions named;
    named.channels = {"R", "A"};
    const CompareResult tested = Compare(ref, test, named);
    EXPECT_EQ(tested.status, Status::Fail);
    EXPECT_TRUE(tested.channels[0].noise_tested);
    EXPECT_FALSE(tested.channels[1].noise_tested);
}

// Direct evaluation of the paper's formulas with a 2D window, no separable
// filtering shared with the implementation.
double BruteForceSsim(const std::vector<float>& x, const std::vector<float>& y, int w, int h) {
    double g[11][11], sum = 0;
    for (int i = 0; i < 11; ++i)
        for (int j = 0; j < 11; ++j)
            sum += g[i][j] = std::exp(-((i - 5) * (i - 5) + (j - 5) * (j - 5)) / (2 * 1.5 * 1.5));
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    double total = 0;
    int n = 0;
    for (int oy = 0; oy + 11 <= h; ++oy)
        for (int ox = 0; ox + 11 <= w; ++ox, ++n) {
            double mx = 0, my = 0;
            for (int i = 0; i < 11; ++i)
                for (int j = 0; j < 11; ++j) {
                    mx += g[i][j] / sum * x[static_cast<std::size_t>((oy + i) * w + ox + j)];
                    my += g[i][j] / sum * y[static_cast<std::size_t>((oy + i) * w + ox + j)];
                }
            double vx = 0, vy = 0, cxy = 0;
            for (int i = 0; i < 11; ++i)
                for (int j = 0; j < 11; ++j) {
                    const double dx = x[static_cast<std::size_t>((oy + i) * w + ox + j)] - mx;
                    const double dy = y[static_cast<std::size_t>((oy + i) * w + ox + j)] - my;
                    vx += g[i][j] / sum * dx * dx;
                    vy += g[i][j] / sum * dy * dy;
                    cxy += g[i][j] / sum * dx * dy;
                }
            total +=
                (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
        }
    return total / n;
}

TEST(Ssim, IdenticalIsOneNoisyIsLessAndMatchesDirectFormula) {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    constexpr int W = 14, H = 12;
    std::vector<float> x(W * H), y(W * H);
    for (float& v : x) v = u(rng);
    for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = std::clamp(x[i] + 0.2f * (u(rng) - 0.5f), 0.0f, 1.0f);

    const auto same = Ssim(x, 1, x, 1, W, H);
    ASSERT_TRUE(same.has_value());
    EXPECT_NEAR(*same, 1.0, 1e-12);  // double round-off only
    const auto noisy = Ssim(x, 1, y, 1, W, H);
    ASSERT_TRUE(noisy.has_value());
    EXPECT_LT(*noisy, 0.99);
    // Same formula, different summation order: agreement to double round-off.
    EXPECT_NEAR(*noisy, BruteForceSsim(x, y, W, H), 1e-12);
}

TEST(Ssim, ConstantImagesReduceToTheLuminanceTerm) {
    // With no variance the structure term is C2 / C2 = 1, leaving
    // (2ab + C1) / (a^2 + b^2 + C1).
    const struct { float a, b; } cases[] = {{0.5f, 0.5f}, {0.2f, 0.4f}, {0.0f, 1.0f}, {0.9f, 0.1f}};
    for (const auto& c : cases) {
        const std::vector<float> x(16 * 16, c.a), y(16 * 16, c.b);
        const double c1 = 1e-4;
        const double a = c.a, b = c.b;
        EXPECT_NEAR(*Ssim(x, 1, y, 1, 16, 16), (2 * a * b + c1) / (a * a + b * b + c1), 1e-9)
            << a << " " << b;  // 1e-9: E[x^2]-E[x]^2 leaves ~1e-16 of fake variance
    }
}

TEST(Ssim, ClampsHdrAndSkipsTinyImages) {
    const std::vector<float> bright(12 * 12, 7.0f), one(12 * 12, 1.0f);
    EXPECT_NEAR(*Ssim(bright, 1, one, 1, 12, 12), 1.0, 1e-12);  // both display as 1
    EXPECT_FALSE(Ssim(one, 1, one, 1, 10, 12).has_value());
    // Interleaved: channel 1 of a 2-channel image against a plain plane.
    std::vector<float> interleaved(2 * 12 * 12, 0.0f);
    for (std::size_t i = 0; i < 12 * 12; ++i) interleaved[2 * i + 1] = 1.0f;
    EXPECT_NEAR(*Ssim(std::span(interleaved).subspan(1), 2, one, 1, 12, 12), 1.0, 1e-12);
}

TEST(Compare, ReportsSsimPerChannel) {
    std::mt19937_64 rng(5);
    const Image ref = NoisyRender(16, 16, 0.5, 0.1, rng, false);
    const CompareResult same = Compare(ref, ref, Options());
    ASSERT_TRUE(same.overall.ssim.has_value());
    EXPECT_NEAR(*same.overall.ssim, 1.0, 1e-12);
    const Image other = NoisyRender(16, 16, 0.5, 0.1, rng, false);
    const CompareResult diff = Compare(ref, other, Options());
    ASSERT_TRUE(diff.channels[0].stats.ssim.has_value());
    EXPECT_LT(*diff.overall.ssim, 0.9);
}

TEST(Difference, AbsoluteAndPerPixelMax) {
    Image ref = Constant(2, 1, {"R", "G"}, 1.0f);
    Image test = Constant(2, 1, {"G", "R"}, 1.0f);
    At(test, 0, 0, 0) = 1.5f;  // G at pixel 0
    At(test, 1, 0, 1) = 0.0f;  // R at pixel 1
    const ChannelPairs pairs = SelectChannels(ref, test, {});
    const Image d = AbsoluteDifference(ref, test, pairs);
    EXPECT_EQ(d.channels, (std::vector<std::string>{"R", "G"}));
    EXPECT_EQ(d.pixels, (std::vector<float>{0.0f, 0.5f, 1.0f, 0.0f}));
    EXPECT_EQ(PerPixelMaxError(ref, test, pairs, false), (std::vector<float>{0.5f, 1.0f}));
    // Relative: 0.5 / 1.25 = 0.4 and 1 / 0.5 = 2.
    const auto rel = PerPixelMaxError(ref, test, pairs, true);
    EXPECT_FLOAT_EQ(rel[0], 0.4f);
    EXPECT_FLOAT_EQ(rel[1], 2.0f);
}

}  // namespace
}  // namespace smear::image
