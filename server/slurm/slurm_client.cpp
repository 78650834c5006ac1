// Slurm's command-line tools as mcbench uses them. Output formats: sbatch(1) --parsable prints
// "JOBID[;CLUSTER]"; sacct(1) -P is '|'-separated; scontrol(1) -o prints one record per line
// of Key=Value words. Job state names: squeue(1), "JOB STATE CODES".
#include "slurm/slurm_client.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "slurm/command_runner.h"

namespace mcb::slurm {
namespace {

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

std::optional<int> ParseIndex(const std::string& s) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::atoi(s.c_str());
}

// The value of "Key=" in a line of Key=Value words, "" when absent.
std::string Field(const std::string& line, const std::string& key) {
  std::size_t pos = 0;
  while ((pos = line.find(key + "=", pos)) != std::string::npos) {
    if (pos == 0 || line[pos - 1] == ' ') {
      const std::size_t start = pos + key.size() + 1;
      const std::size_t end = line.find(' ', start);
      return line.substr(start, end == std::string::npos ? std::string::npos : end - start);
    }
    pos += key.size();
  }
  return "";
}

}  // namespace

const char* TaskStateName(TaskState s) {
  switch (s) {
    case TaskState::kPending: return "pending";
    case TaskState::kRunning: return "running";
    case TaskState::kCompleted: return "completed";
    case TaskState::kFailed: return "failed";
    case TaskState::kCancelled: return "cancelled";
    case TaskState::kGone: return "gone";
  }
  return "gone";
}

TaskState TaskStateFromSlurm(const std::string& word) {
  std::string w = word.substr(0, word.find_first_of(" +"));
  if (w == "PENDING" || w == "REQUEUED" || w == "REQUEUE_HOLD" || w == "REQUEUE_FED" ||
      w == "RESV_DEL_HOLD" || w == "SUSPENDED" || w == "STOPPED" || w == "RESIZING")
    return TaskState::kPending;
  if (w == "RUNNING" || w == "CONFIGURING" || w == "COMPLETING" || w == "SIGNALING" ||
      w == "STAGE_OUT")
    return TaskState::kRunning;
  if (w == "COMPLETED") return TaskState::kCompleted;
  if (w == "CANCELLED") return TaskState::kCancelled;
  return TaskState::kFailed;  // FAILED, TIMEOUT, NODE_FAIL, OUT_OF_MEMORY, PREEMPTED, BOOT_FAIL, DEADLINE
}

std::optional<std::vector<int>> ParseIndexList(const std::string& text) {
  std::string list = text.substr(0, text.find('%'));
  if (!list.empty() && list.front() == '[' && list.back() == ']') list = list.substr(1, list.size() - 2);
  std::vector<int> out;
  std::stringstream in(list);
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto dash = part.find('-');
    auto a = ParseIndex(part.substr(0, dash));
    auto b = dash == std::string::npos ? a : ParseIndex(part.substr(dash + 1));
    if (!a || !b || *b < *a || *b - *a > 1'000'000) return std::nullopt;
    for (int i = *a; i <= *b; ++i) out.push_back(i);
  }
  if (out.empty()) return std::nullopt;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string FormatIndexList(const std::vector<int>& indices) {
  std::vector<int> v = indices;
  std::sort(v.begin(), v.end());
  std::string out;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(v[i]);
    if (j > i) out += "-" + std::to_string(v[j]);
    i = j + 1;
  }
  return out;
}

std::map<int, TaskState> ParseScontrolTasks(const std::string& text, const std::string& array_id) {
  std::map<int, TaskState> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (Field(line, "ArrayJobId") != array_id) continue;
    auto indices = ParseIndexList(Field(line, "ArrayTaskId"));
    if (!indices) continue;
    const TaskState s = TaskStateFromSlurm(Field(line, "JobState"));
    for (int i : *indices) out[i] = s;
  }
  return out;
}

std::map<int, TaskState> ParseSacctTasks(const std::string& text, const std::string& array_id) {
  std::map<int, TaskState> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    const std::string id = Trim(line.substr(0, bar));
    const std::string prefix = array_id + "_";
    if (id.rfind(prefix, 0) != 0) continue;
    auto indices = ParseIndexList(id.substr(prefix.size()));
    if (!indices) continue;
    const TaskState s = TaskStateFromSlurm(Trim(line.substr(bar + 1)));
    for (int i : *indices) out[i] = s;
  }
  return out;
}

std::optional<std::string> SlurmClient::Submit(const Submission& submission, std::string* error) const {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  if (submission.array) argv.push_back("--array=" + FormatIndexList(*submission.array));
  if (!submission.dependency.empty()) argv.push_back("--dependency=" + submission.dependency);
  argv.push_back(submission.script_path);
  const CommandOutput r = RunProgram(argv);
  const std::string id = Trim(r.out.substr(0, r.out.find(';')));
  if (!r.ok() || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    *error = r.Describe(argv);
    return std::nullopt;
  }
  return id;
}

bool SlurmClient::Cancel(const std::vector<std::string>& job_ids, std::string* error) const {
  if (job_ids.empty()) return true;
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), job_ids.begin(), job_ids.end());
  const CommandOutput r = RunProgram(argv);
  if (!r.ok()) {
    *error = r.Describe(argv);
    return false;
  }
  return true;
}

std::map<int, TaskState> SlurmClient::Tasks(const std::string& array_id) const {
  const CommandOutput acct = RunProgram({"sacct", "-j", array_id, "-X", "-n", "-P", "-o", "JobID,State"});
  if (acct.ok()) {
    auto tasks = ParseSacctTasks(acct.out, array_id);
    if (!tasks.empty()) return tasks;
  }
  const CommandOutput ctl = RunProgram({"scontrol", "show", "job", array_id, "-o"});
  return ctl.ok() ? ParseScontrolTasks(ctl.out, array_id) : std::map<int, TaskState>{};
}

TaskState SlurmClient::JobState(const std::string& job_id) const {
  const CommandOutput acct = RunProgram({"sacct", "-j", job_id, "-X", "-n", "-P", "-o", "JobID,State"});
  if (acct.ok()) {
    std::stringstream in(acct.out);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind(job_id + "|", 0) == 0) return TaskStateFromSlurm(Trim(line.substr(job_id.size() + 1)));
  }
  const CommandOutput ctl = RunProgram({"scontrol", "show", "job", job_id, "-o"});
  if (!ctl.ok()) return TaskState::kGone;
  const std::string state = Field(ctl.out, "JobState");
  return state.empty() ? TaskState::kGone : TaskStateFromSlurm(state);
}

}  // namespace mcb::slurm
