// `holistic batch`: many inputs through one pipeline in one process.
//
// plan_batch turns the command line's INPUTS into a list of inputs, each with the name
// its result is written under (OUTDIR/<name>.json, pictures in OUTDIR/<name>/):
//   - a folder holding detections.json is one Total3D-style input, named after the folder;
//   - any other folder stands for every *.json directly inside it (sorted by name), or,
//     when it holds none, for every photo (*.jpg, *.jpeg, *.png) directly inside it (for
//     --route run: `holistic run photo.jpg` on each);
//   - a file ending in .txt or .lst is a list file: one path a line (relative to the list
//     file's folder; blank lines and lines starting with '#' skipped), each expanded as
//     an argument is (lists do not nest);
//   - any other file is one input (a scene document, or a photo for --route run), named
//     after its stem (scene.json -> scene).
// Names that collide are all lengthened, deterministically and whatever the order of the
// arguments, by their parent folders joined with "__" (a/init.json and b/init.json
// become a__init and b__init), as many as it takes; "summary" is reserved for
// OUTDIR/summary.json and lengthened the same way. The same path given twice is refused.
//
// run_batch runs a caller's job on each input on N threads, skipping inputs whose
// outputs are already there (a killed batch resumes; outputs are written atomically, so
// a result is whole or absent), and reports what happened per input, in input order.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace holistic {

struct BatchInput {
  std::string path;     // as given (list entries joined to the list's folder)
  std::string name;     // the output's name, unique in the batch
  bool total3d = false; // a Total3D-style folder, not a document
};

// An argument that yielded no input: a missing path, a folder with no *.json, an
// unreadable list file. Reported with the failed inputs; the batch goes on without it.
struct BatchProblem {
  std::string path;
  std::string message;
};

struct BatchPlan {
  std::vector<BatchInput> inputs;
  std::vector<BatchProblem> problems;
};

// Throws InputError (naming the path) when the same input is given twice.
BatchPlan plan_batch(const std::vector<std::string>& arguments);

struct BatchOptions {
  std::string out_dir;
  int threads = 1;
  bool render = false;   // results also have a pictures folder OUTDIR/<name>/
  bool force = false;    // redo inputs whose outputs exist
  std::string route = "infer";  // recorded in summary.json
  int abort_after = -1;  // test hook: end the process abruptly (as a kill would) after
                         // this many results are written; -1 never
  bool validate(std::string* error) const;
};

// Where input `name`'s outputs go.
std::string batch_output_path(const BatchOptions& options, const std::string& name);
std::string batch_picture_dir(const BatchOptions& options, const std::string& name);

// The job's outcome for one input. Either the job has written its outputs itself,
// atomically (with pictures: the document, then the pictures folder renamed into
// place), or it returns the document's text in `document` and run_batch writes it
// (atomically, on writer threads, so that the workers compute while a file is synced).
struct BatchJobResult {
  bool ok = false;
  bool internal = false;              // failed by a defect rather than bad input
  std::string message;                // why it failed
  std::vector<std::string> warnings;
  std::string document;               // when not empty: to be written to output_path
};
using BatchJob = std::function<BatchJobResult(const BatchInput& input, const std::string& output_path,
                                              const std::string& picture_dir)>;

enum class BatchStatus { kDone, kSkipped, kFailed };

struct BatchEntry {
  BatchInput input;
  BatchStatus status = BatchStatus::kFailed;
  std::string message;
  std::vector<std::string> warnings;
  double seconds = 0;  // the job's wall time (0 when skipped)
};

struct BatchReport {
  std::vector<BatchEntry> entries;       // in plan order
  std::vector<BatchProblem> problems;    // arguments that yielded no input
  int done = 0, skipped = 0, failed = 0; // failed counts problems too
  bool internal_failure = false;
  double wall_seconds = 0;
  int threads = 1;
  // The figures of summary.json: counts, failures with their messages, timings.
  nlohmann::json to_json(const BatchOptions& options) const;
};

// Called after each input, from the worker that ran it (serialised by run_batch):
// inputs finished so far (skipped ones included) and the total.
using BatchProgress = std::function<void(int finished, int total, const BatchEntry& entry)>;

// The steps of run_batch, for runners that spread the inputs over other machines (the
// Python package's Dask runner): OUTDIR created and cleared of what a killed run of
// these inputs left (temporaries, pictures folders not renamed into place; throws
// std::runtime_error when OUTDIR cannot be made); whether an input's outputs are all
// there (it is then skipped unless options.force); summary.json written atomically.
void prepare_batch_dir(const BatchOptions& options, const std::vector<BatchInput>& inputs);
bool batch_finished_before(const BatchOptions& options, const std::string& name);
void write_batch_summary(const BatchReport& report, const BatchOptions& options);

// Runs `job` on every input not already done and writes OUTDIR/summary.json
// (atomically). Throws std::runtime_error when OUTDIR cannot be created or the summary
// cannot be written; a job's failure is an entry, never an exception.
BatchReport run_batch(const BatchPlan& plan, const BatchOptions& options, const BatchJob& job,
                      const BatchProgress& progress = {});

}  // namespace holistic
