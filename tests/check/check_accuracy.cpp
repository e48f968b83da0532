// SPDX-License-Identifier: GPL-3.0-or-later
// Prints the detection table of docs/check.md: per trial, false problems per 1,000 frames on the trial as it is,
// and per kind the recall over injected faults (one fault per copy, N copies). --seed S picks another set of
// faults (S = 1, the default, is the set ctest's recall checks use; docs/check.md reports S = 2, the
// thresholds were tuned on S = 1).
//   check_accuracy [--runs N] [--seed S] [--verbose] FILE...
#include "fault_injection.h"

#include <trajfill/check/problems.h>
#include <trajfill/io/formats.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

using namespace trajfill;

int main(int argc, char** argv)
{
    int runs = 40;
    std::uint64_t seedSet = 1;
    bool verbose = false;
    std::vector<std::string> files;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc)
            runs = std::atoi(argv[++i]);
        else if (a == "--seed" && i + 1 < argc)
            seedSet = std::strtoull(argv[++i], nullptr, 10);
        else if (a == "--verbose")
            verbose = true;
        else
            files.push_back(a);
    }
    const std::vector<ProblemKind> kinds = { ProblemKind::Spike, ProblemKind::Swap, ProblemKind::Frozen,
        ProblemKind::EdgeJump };
    std::printf("| trial | frames | markers | false problems (by kind) | per 1,000 frames |");
    for (auto k : kinds)
        std::printf(" %s recall |", toString(k));
    std::printf("\n|---|---|---|---|---|");
    for (std::size_t k = 0; k < kinds.size(); ++k)
        std::printf("---|");
    std::printf("\n");
    for (const auto& file : files) {
        auto r = readTrialFile(file);
        if (!r) {
            std::fprintf(stderr, "%s: %s\n", file.c_str(), r.error().message.c_str());
            continue;
        }
        const Trial& clean = r->trial;
        const auto base = findProblems(clean);
        std::map<std::string, int> byKind;
        for (const auto& p : base) {
            ++byKind[toString(p.kind)];
            if (verbose)
                std::fprintf(stderr, "  clean %s: %s\n", toString(p.kind), p.reason.c_str());
        }
        std::string kindText;
        for (const auto& [k, v] : byKind)
            kindText += (kindText.empty() ? "" : ", ") + k + " " + std::to_string(v);
        const auto name = file.substr(file.find_last_of('/') + 1);
        std::printf("| %s | %zu | %zu | %zu%s | %.2f |", name.c_str(), clean.frameCount(),
            physicalMarkers(clean).size(), base.size(), kindText.empty() ? "" : (" (" + kindText + ")").c_str(),
            1000.0 * static_cast<double>(base.size()) / static_cast<double>(clean.frameCount()));
        for (auto kind : kinds) {
            int tried = 0, found = 0;
            for (int seed = 1; seed <= runs; ++seed) {
                Trial t = clean;
                // Set 1 is copy i seeded with i x 7919 + kind, the seeds of check_test's recall checks.
                const std::uint64_t copy = (seedSet - 1) * 1000003u + static_cast<std::uint64_t>(seed);
                std::mt19937_64 rng(copy * 7919u + static_cast<std::uint64_t>(kind));
                const auto fault = test::injectFault(t, kind, rng);
                if (!fault)
                    continue;
                ++tried;
                const auto ps = findProblems(t);
                if (test::detected(ps, *fault))
                    ++found;
                else if (verbose) {
                    std::fprintf(stderr, "  missed (copy %d) %s\n", seed, fault->what.c_str());
                    for (const auto& p : ps)
                        if (std::find(p.markers.begin(), p.markers.end(), fault->markers.front()) != p.markers.end()
                            && p.frames.begin < fault->frames.end + 10 && fault->frames.begin < p.frames.end + 10)
                            std::fprintf(stderr, "    found instead: %s: %s\n", toString(p.kind), p.reason.c_str());
                }
            }
            if (tried == 0)
                std::printf(" - |");
            else
                std::printf(" %d/%d (%.0f%%) |", found, tried, 100.0 * found / tried);
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    return 0;
}
