// The records a cut or a lab test reports (the JSON every command prints and the
// campaign stores) and the files it leaves: signals, curves, plots.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/cutting/cutting.h"
#include "core/lab/lab.h"

namespace rockcut {

struct Material;

// One pass of a cut: Ac, E, S, M, force statistics, cracks, steady window.
nlohmann::ordered_json pass_json(const PassResult& p, int dim);
// The whole cut: its parameters, the first pass at the top level, every pass under "passes".
nlohmann::ordered_json cut_record(const CutJob& job, const CutResult& r);
// passN_signals.h5/.csv and passN_forces.png under dir; returns their paths per pass.
nlohmann::ordered_json write_cut_files(const CutJob& job, const CutResult& r,
                                       const std::string& dir);

nlohmann::ordered_json lab_record(const LabResult& r, const Material& m);
// curve.csv, curve.h5 and stress_strain.png under dir; returns their paths.
nlohmann::ordered_json write_lab_files(const LabResult& r, const std::string& dir);

}  // namespace rockcut
