// `smear figure KIND SCENE --object NAME`: teaching figures (arc length,
// speed, slerp, Euler angles, channels drawn from a scene's keys; strobe and
// motion rendered) as SVG, PDF or PNG. The kinds are a table in
// figure/figures.h; this file only parses.

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/limit_options.h"
#include "figure/canvas.h"
#include "figure/figures.h"
#include "scene/loader.h"
#include "util/text.h"

namespace smear::cli {
namespace {

struct FigureCommandOptions {
    std::string kind;
    std::string scene;
    std::string object;
    std::string out;
    std::string plane;
    std::string axis;
    std::string size;
    int marks = 10;
    std::optional<double> from, to;
    double dpi = 144.0;
    std::optional<int> frame, render_width, spp, grid;
    std::optional<double> arrow_scale;
    int instants = 5;
    int threads = 0;
    std::string span;
    std::string composite = "fade";
    ResourceLimits limits;
};

// "WxH" in points.
void ParseSize(const std::string& text, figure::FigureOptions* options) {
    const size_t x = text.find('x');
    auto fail = [&]() {
        return std::invalid_argument(fmt::format(
            "--size \"{}\": expected WIDTHxHEIGHT in points, each 100 to 10000 (e.g. 960x400)",
            text));
    };
    if (x == std::string::npos) throw fail();
    try {
        size_t used = 0;
        const std::string w = text.substr(0, x), h = text.substr(x + 1);
        const double width = std::stod(w, &used);
        if (used != w.size()) throw fail();
        const double height = std::stod(h, &used);
        if (used != h.size()) throw fail();
        if (!(width >= 100.0 && width <= 10000.0 && height >= 100.0 && height <= 10000.0))
            throw fail();
        options->width = width;
        options->height = height;
    } catch (const std::logic_error&) {
        throw fail();
    }
}

void RunFigure(const FigureCommandOptions& o) {
    const figure::FigureKind* kind = figure::FindFigureKind(o.kind);
    if (kind == nullptr) {
        std::vector<std::string_view> names;
        std::string list;
        for (const figure::FigureKind& k : figure::FigureKinds()) {
            names.push_back(k.name);
            list += fmt::format("{}{}", list.empty() ? "" : ", ", k.name);
        }
        throw std::invalid_argument(fmt::format("unknown figure kind \"{}\"{}; expected one of {}",
                                                o.kind, DidYouMean(o.kind, names), list));
    }
    figure::FigureOptions options;
    options.marks = o.marks;
    options.from_degrees = o.from;
    options.to_degrees = o.to;
    if (!o.plane.empty()) options.plane = figure::ParsePlane(o.plane);
    if (!o.axis.empty()) options.axis = figure::ParseAxis(o.axis);
    if (!o.size.empty()) ParseSize(o.size, &options);
    options.frame = o.frame;
    options.render_width = o.render_width;
    options.spp = o.spp;
    options.threads = o.threads;
    options.instants = o.instants;
    if (!o.span.empty()) options.span = figure::ParseSpan(o.span);
    options.composite = figure::ParseComposite(o.composite);
    options.grid = o.grid;
    options.arrow_scale = o.arrow_scale;
    const std::string out = o.out.empty() ? o.kind + ".svg" : o.out;
    figure::OutputFormatForPath(out);  // a bad extension fails before any work

    const bool needs_object = kind->needs_object(options);
    std::optional<scene::Scene> scene;
    if (!o.scene.empty()) {
        // Only the rendered kinds read the meshes; the others need the animation alone.
        scene = scene::LoadScene(
            o.scene, scene::LoadOptions{.load_meshes = kind->needs_meshes, .limits = o.limits});
        for (const Diagnostic& w : scene->warnings)
            std::fprintf(stderr, "%s\n", w.ToString().c_str());
    } else if (needs_object) {
        throw std::invalid_argument(
            fmt::format("smear figure {} needs a SCENE file and --object NAME", o.kind));
    }
    figure::FigureRequest request;
    request.options = options;
    if (scene) request.scene = &*scene;
    if (needs_object || !o.object.empty()) {
        if (o.object.empty())
            throw std::invalid_argument(fmt::format("smear figure {} needs --object NAME", o.kind));
        if (!scene)
            throw std::invalid_argument(
                fmt::format("--object \"{}\" needs a SCENE file to look it up in", o.object));
        const int index = scene->FindObject(o.object);
        if (index < 0) {
            std::vector<std::string_view> names;
            std::string list;
            for (const scene::Object& obj : scene->objects) {
                names.push_back(obj.name);
                list += fmt::format("{}\"{}\"", list.empty() ? "" : ", ", obj.name);
            }
            throw std::invalid_argument(fmt::format("{} has no object \"{}\"{}; it has {}", o.scene,
                                                    o.object, DidYouMean(o.object, names), list));
        }
        request.object = index;
    }
    const figure::Figure fig = kind->build(request);
    figure::CanvasOptions canvas;
    canvas.png_dpi = o.dpi;
    figure::WriteFigure(fig, out, canvas);
    std::printf("wrote %s (%s figure, %.0fx%.0f pt)\n", out.c_str(), o.kind.c_str(), fig.width,
                fig.height);
}

void AddFigureCommand(CLI::App& app) {
    auto o = std::make_shared<FigureCommandOptions>();
    std::string kinds;
    for (const figure::FigureKind& k : figure::FigureKinds())
        kinds += fmt::format("\n  {:<10} {}", k.name, k.summary);
    CLI::App* cmd = app.add_subcommand("figure",
                                       "Draw a teaching figure from a scene: vector SVG or "
                                       "PDF, or PNG, chosen by the --out "
                                       "extension. Kinds:" +
                                           kinds + "\nSee docs/figures.md.");
    cmd->add_option("KIND", o->kind, "The figure to draw (see above)")->required();
    cmd->add_option("SCENE", o->scene,
                    "The scene file (optional only for slerp with --from and --to)");
    cmd->add_option("--object,-o", o->object, "The object whose keys the figure shows");
    cmd->add_option("--out", o->out, "Output file: .svg, .pdf or .png (default KIND.svg)");
    cmd->add_option("--marks", o->marks,
                    "Steps between marks: of u and s (arclength), of u (slerp), of time per "
                    "segment (euler)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    cmd->add_option("--plane", o->plane,
                    "arclength: project the path onto xy, xz or yz (default: the two axes of "
                    "largest extent)");
    cmd->add_option("--from", o->from,
                    "slerp: start rotation in degrees about one axis, instead of the keys");
    cmd->add_option("--to", o->to, "slerp: end rotation in degrees (with --from)");
    cmd->add_option("--axis", o->axis,
                    "euler: the body axis whose tip is traced: x, y, z, -x, ... or a,b,c "
                    "(default: whichever of +X, +Y, +Z moves farthest)");
    cmd->add_option("--size", o->size, "Page size WIDTHxHEIGHT in points (default per kind)");
    cmd->add_option("--dpi", o->dpi, "PNG resolution in pixels per inch")
        ->check(CLI::Range(10.0, 2400.0))
        ->capture_default_str();
    cmd->add_option("--frame", o->frame,
                    "strobe, motion: the frame to render (default: the scene's first)");
    cmd->add_option("--render-width", o->render_width,
                    "strobe, motion: render width in pixels, height by the scene's aspect "
                    "(default 320, or the scene's width if smaller)")
        ->check(CLI::Range(8, 8192));
    cmd->add_option("--spp", o->spp,
                    "strobe, motion: samples per pixel (default 8; strobe: of each instant, and "
                    "K times that for the blurred frame)")
        ->check(CLI::Range(1, 65536));
    cmd->add_option("--threads", o->threads, "strobe, motion: render threads (0 = every core)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--instants", o->instants, "strobe: how many sharp instants K")
        ->check(CLI::Range(2, 32))
        ->capture_default_str();
    cmd->add_option("--span", o->span,
                    "strobe: the exposure START:END in seconds for both panels (default: the "
                    "frame's shutter)");
    cmd->add_option("--composite", o->composite,
                    "strobe: fade (each instant over the last, older ones fainter) or average (the "
                    "mean of the instants)")
        ->capture_default_str();
    cmd->add_option("--grid", o->grid,
                    "motion: pixels between arrows (default: render width / 32)");
    cmd->add_option("--arrow-scale", o->arrow_scale,
                    "motion: drawn arrow length per pixel of motion (default: a 1-2-5 number that "
                    "keeps arrows within the grid)");
    AddLimitOptions(cmd, &o->limits);
    cmd->callback([o]() { RunFigure(*o); });
}

}  // namespace

static CommandRegistrar reg(50, &AddFigureCommand);

}  // namespace smear::cli
