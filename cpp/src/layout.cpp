#include "sparsecoord/layout.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <queue>
#include <sstream>

namespace sparsecoord {
namespace {

constexpr const char* kMapChars = "'#' wall, '.' free, '*' shaded, '1'-'9' start, 'G' shared goal, 'a'-'i' goal of agent 1-9";
constexpr const char* kKeys = "name, provenance, faithful, goal_reward, collisions, agents, goals, goal N, start N, thin_wall";
constexpr int kMapAgents = 9;  // agents whose start and goal the map's characters can mark
constexpr std::size_t kQuoteLimit = 60;  // characters of the offending text an error repeats
constexpr std::size_t kMaxNameBytes = 200;  // a layout's name: it keys runs and heads tables
constexpr const char* kUtf8Bom = "\xEF\xBB\xBF";

struct Location {
  int line = 0;
  int col = 0;
};

struct GoalSpec {
  Cell cell;
  Location where;
};

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string hex_digits(unsigned char byte) {
  static constexpr const char* kDigits = "0123456789abcdef";
  return {kDigits[byte >> 4], kDigits[byte & 0xF]};
}

// A terminal control at text[at] (reading no further than `end`): C0 (below space) or DEL, one
// byte, or C1 (U+0080-U+009F, bytes C2 80-9F in UTF-8), two bytes; 0 when there is none.
// Names and provenance lines reach terminals, so they may hold none.
std::size_t control_at(const std::string& text, std::size_t at, std::size_t end) {
  const auto byte = static_cast<unsigned char>(text[at]);
  if (byte < 0x20 || byte == 0x7F) return 1;
  if (byte != 0xC2 || at + 1 >= end) return 0;
  const auto next = static_cast<unsigned char>(text[at + 1]);
  return next >= 0x80 && next <= 0x9F ? 2 : 0;
}

bool has_control(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (control_at(text, i, text.size())) return true;
  return false;
}

// The offending text for an error message: shortened, so a huge line is not echoed whole.
// Control characters are escaped (\xNN, \u00NN) so that the message prints as one clean line.
std::string quote(const std::string& text) {
  std::size_t cut = std::min(text.size(), kQuoteLimit);
  while (cut > 0 && cut < text.size() && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // whole UTF-8 characters
  std::string shown;
  for (std::size_t i = 0; i < cut; ++i) {
    const std::size_t control = control_at(text, i, cut);
    if (control == 2) shown += "\\u00" + hex_digits(static_cast<unsigned char>(text[++i]));
    else if (control == 1) shown += "\\x" + hex_digits(static_cast<unsigned char>(text[i]));
    else shown += text[i];
  }
  if (cut == text.size()) return "'" + shown + "'";
  return "'" + shown + "...' (" + std::to_string(text.size()) + " bytes)";
}

// The name a layout without a 'name:' line takes: its source's file name without directories
// or extension (so that no machine path enters run keys and tables).
std::string stem_of(const std::string& source) {
  const std::size_t slash = source.find_last_of("/\\");
  std::string base = slash == std::string::npos ? source : source.substr(slash + 1);
  const std::size_t dot = base.rfind('.');
  if (dot != std::string::npos && dot > 0) base.erase(dot);
  std::string name;  // a file name may hold control characters too: each becomes '_'
  for (std::size_t i = 0; i < base.size(); ++i) {
    const std::size_t control = control_at(base, i, base.size());
    name += control ? '_' : base[i];
    if (control == 2) ++i;
  }
  return name.empty() ? "layout" : name;
}

// Length of the well-formed UTF-8 sequence at `at` (Unicode's table 3-7: no overlong forms,
// no surrogates, nothing above U+10FFFF), or 0 when the bytes there are not one.
std::size_t utf8_sequence_length(const std::string& text, std::size_t at) {
  const auto byte = [&](std::size_t k) {
    return at + k < text.size() ? static_cast<unsigned char>(text[at + k]) : static_cast<unsigned char>(0);
  };
  const unsigned char lead = byte(0);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // allowed range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) length = 2;
  else if (lead >= 0xE0 && lead <= 0xEF) length = 3, low = lead == 0xE0 ? 0xA0 : 0x80, high = lead == 0xED ? 0x9F : 0xBF;
  else if (lead >= 0xF0 && lead <= 0xF4) length = 4, low = lead == 0xF0 ? 0x90 : 0x80, high = lead == 0xF4 ? 0x8F : 0xBF;
  else return 0;
  if (byte(1) < low || byte(1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k)
    if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
  return length;
}

// Byte offset of the first byte that is not part of well-formed UTF-8, or npos.
std::size_t invalid_utf8_at(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length == 0) return i;
    i += length;
  }
  return std::string::npos;
}

// The whole (already validated) UTF-8 character starting at byte `at`.
std::string utf8_character(const std::string& text, std::size_t at) {
  std::size_t end = at + 1;
  while (end < text.size() && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) ++end;
  return text.substr(at, end - at);
}

std::string hex_byte(unsigned char byte) { return "0x" + hex_digits(byte); }

// Builds a Layout from text, keeping line/column context for error messages.
class Parser {
 public:
  Parser(const std::string& text, std::string source) : source_(std::move(source)) {
    const bool bom = text.compare(0, 3, kUtf8Bom) == 0;
    std::istringstream in(bom ? text.substr(3) : text);
    std::string line;
    while (std::getline(in, line)) lines_.push_back(line);
    layout_.source = source_;
  }

  Layout run() {
    check_encoding();
    std::size_t i = parse_header();
    parse_map(i);
    index_states();
    apply_thin_walls();
    assign_goals();
    check_reachability();
    return std::move(layout_);
  }

 private:
  [[noreturn]] void fail(Location at, const std::string& what) const {
    std::ostringstream msg;
    msg << source_ << ":" << at.line << ":" << at.col << ": " << what;
    throw LayoutError(msg.str());
  }

  void check_encoding() const {
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const std::size_t at = invalid_utf8_at(lines_[i]);
      if (at != std::string::npos)
        fail({static_cast<int>(i) + 1, static_cast<int>(at) + 1},
             "not UTF-8 text (byte " + hex_byte(static_cast<unsigned char>(lines_[i][at])) +
                 "); layout files are UTF-8");
    }
  }

  // Header: `key: value` lines (and `#` comments) up to the line `map:`.
  std::size_t parse_header() {
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const std::string line = trim(lines_[i]);
      const int number = static_cast<int>(i) + 1;
      if (line.empty() || line[0] == '#') continue;
      const auto colon = line.find(':');
      if (colon == std::string::npos)
        fail({number, 1}, "expected 'key: value' or 'map:', got " + quote(line));
      const std::string key = lower(trim(line.substr(0, colon)));
      const std::string value = trim(line.substr(colon + 1));
      const auto value_start = lines_[i].find_first_not_of(" \t", lines_[i].find(':') + 1);
      const int value_col = static_cast<int>(value_start == std::string::npos ? lines_[i].size() : value_start) + 1;
      if (key == "map") {
        if (!value.empty()) fail({number, value_col}, "expected nothing after 'map:'");
        return i + 1;
      }
      header_entry(key, value, {number, value_col});
    }
    fail({static_cast<int>(lines_.size()) + 1, 1}, "expected a 'map:' line followed by the map rows");
  }

  void header_entry(const std::string& key, const std::string& value, Location at) {
    if (key == "name") {
      if (value.empty()) fail(at, "expected a non-empty name");
      if (value.size() > kMaxNameBytes)
        fail(at, "expected a name of at most " + std::to_string(kMaxNameBytes) + " bytes, got " + quote(value));
      if (has_control(value)) fail(at, "expected a name without control characters, got " + quote(value));
      layout_.name = value;
    } else if (key == "provenance") {
      if (has_control(value)) fail(at, "expected a provenance without control characters, got " + quote(value));
      layout_.provenance = value;
    } else if (key == "faithful") {
      const std::string v = lower(value);
      if (v == "yes" || v == "true") layout_.faithful = true;
      else if (v == "no" || v == "false") layout_.faithful = false;
      else fail(at, "expected 'yes' or 'no' for faithful, got " + quote(value));
    } else if (key == "goal_reward") {
      layout_.goal_reward = parse_number(value, at, "goal_reward");
      if (!(std::abs(layout_.goal_reward) <= kMaxReward))
        fail(at, "expected a finite number for goal_reward in [-1e12, 1e12], got " + quote(value));
    } else if (key == "collisions") {
      const std::string v = lower(value);
      if (v == "anywhere") layout_.collisions = CollisionScope::Anywhere;
      else if (v == "shaded") layout_.collisions = CollisionScope::Shaded;
      else fail(at, "expected 'anywhere' or 'shaded' for collisions, got " + quote(value));
    } else if (key == "agents") {
      declared_agents_ = parse_agent_count(value, at);
      declared_agents_at_ = at;
    } else if (key == "goals") {
      if (lower(value) != "swapped") fail(at, "expected 'swapped' for goals, got " + quote(value));
      goals_swapped_ = true;
      goals_swapped_at_ = at;
    } else if (key.rfind("goal ", 0) == 0) {
      const int agent = parse_agent_number(trim(key.substr(5)), "goal", at);
      if (explicit_goals_[agent]) fail(at, "duplicate 'goal " + std::to_string(agent + 1) + "' line");
      explicit_goals_[agent] = GoalSpec{parse_cell(value, at), at};
    } else if (key.rfind("start ", 0) == 0) {
      const int agent = parse_agent_number(trim(key.substr(6)), "start", at);
      if (header_starts_[agent]) fail(at, "duplicate 'start " + std::to_string(agent + 1) + "' line");
      header_starts_[agent] = GoalSpec{parse_cell(value, at), at};
    } else if (key == "thin_wall") {
      std::istringstream parts(value);
      std::string a, b, extra;
      parts >> a >> b >> extra;
      if (a.empty() || b.empty() || !extra.empty())
        fail(at, "expected 'thin_wall: ROW,COL ROW,COL' (two adjacent cells)");
      thin_walls_.push_back({parse_cell(a, at), parse_cell(b, at), at});
    } else {
      fail(at, "unknown key " + quote(key) + "; expected one of: " + kKeys);
    }
  }

  double parse_number(const std::string& value, Location at, const std::string& what) const {
    try {
      std::size_t used = 0;
      const double x = std::stod(value, &used);
      if (used == value.size()) return x;
    } catch (const std::exception&) {
    }
    fail(at, "expected a number for " + what + ", got " + quote(value));
  }

  // N of a 'goal N' or 'start N' key, as an agent index (0-based).
  int parse_agent_number(const std::string& text, const std::string& what, Location at) const {
    const bool digits = !text.empty() && text.size() <= 2 && text[0] != '0' &&
                        std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
    const int number = digits ? std::stoi(text) : 0;
    if (number < 1 || number > kMaxAgents)
      fail(at, "expected '" + what + " N' with N in 1.." + std::to_string(kMaxAgents) + ", got " + quote(what + " " + text));
    return number - 1;
  }

  int parse_agent_count(const std::string& value, Location at) const {
    const bool digits = !value.empty() && value.size() <= 2 &&
                        std::all_of(value.begin(), value.end(), [](unsigned char c) { return std::isdigit(c); });
    const int count = digits ? std::stoi(value) : 0;
    if (count < 1 || count > kMaxAgents)
      fail(at, "expected a whole number of agents in 1.." + std::to_string(kMaxAgents) + ", got " + quote(value));
    return count;
  }

  Cell parse_cell(const std::string& value, Location at) const {
    int row = 0, col = 0;
    char comma = 0, rest = 0;
    std::istringstream in(value);
    if (!(in >> row >> comma >> col) || comma != ',' || (in >> rest))
      fail(at, "expected a cell as 'ROW,COL', got " + quote(value));
    return {row, col};
  }

  void parse_map(std::size_t first) {
    std::size_t last = lines_.size();
    while (last > first && trim(lines_[last - 1]).empty()) --last;
    if (last == first) fail({static_cast<int>(first) + 1, 1}, "expected map rows after 'map:'");
    map_first_line_ = static_cast<int>(first) + 1;
    const std::size_t width = lines_[first].size();
    if (width > 0 && last - first > kMaxLayoutCells / width)
      fail({map_first_line_, 1}, "map too large: " + std::to_string(last - first) + " rows of " + std::to_string(width) +
                                     " columns; at most " + std::to_string(kMaxLayoutCells) + " cells");
    layout_.rows = static_cast<int>(last - first);
    for (std::size_t i = first; i < last; ++i) {
      std::string row = lines_[i];
      while (!row.empty() && (row.back() == '\r' || row.back() == ' ' || row.back() == '\t')) row.pop_back();
      const int number = static_cast<int>(i) + 1;
      const auto non_ascii = std::find_if(row.begin(), row.end(), [](unsigned char c) { return c >= 0x80; });
      if (non_ascii != row.end()) {
        const auto at = static_cast<std::size_t>(non_ascii - row.begin());
        fail({number, static_cast<int>(at) + 1},
             "unknown map character " + quote(utf8_character(row, at)) + "; expected " + kMapChars);
      }
      if (i == first) layout_.cols = static_cast<int>(row.size());
      if (static_cast<int>(row.size()) != layout_.cols) {
        std::ostringstream what;
        what << "ragged map: expected " << layout_.cols << " columns like the first row, got "
             << row.size();
        fail({number, static_cast<int>(std::min(row.size(), static_cast<std::size_t>(layout_.cols))) + 1},
             what.str());
      }
      map_.push_back(row);
    }
    read_map_chars();
  }

  void read_map_chars() {
    kind_.assign(static_cast<std::size_t>(layout_.rows) * layout_.cols, 0);
    for (int r = 0; r < layout_.rows; ++r) {
      for (int c = 0; c < layout_.cols; ++c) {
        const char ch = map_[r][c];
        const Location at{map_first_line_ + r, c + 1};
        char& kind = kind_[static_cast<std::size_t>(r) * layout_.cols + c];
        if (ch == '#') continue;
        kind = (ch == '*') ? 2 : 1;
        if (ch == '.' || ch == '*') continue;
        if (ch >= '1' && ch <= '9') {
          add_start(ch - '1', {r, c}, at);
        } else if (ch == 'G') {
          shared_goals_.push_back({{r, c}, at});
        } else if (ch >= 'a' && ch < 'a' + kMapAgents) {
          const int agent = ch - 'a';
          if (map_goals_[agent]) fail(at, std::string("duplicate goal '") + ch + "' of agent " + std::to_string(agent + 1));
          map_goals_[agent] = GoalSpec{{r, c}, at};
        } else {
          fail(at, "unknown map character " + quote(utf8_character(map_[r], c)) + "; expected " + kMapChars);
        }
      }
    }
  }

  void add_start(int agent, Cell cell, Location at) {
    if (start_cells_[agent]) fail(at, "duplicate start of agent " + std::to_string(agent + 1));
    start_cells_[agent] = cell;
    start_at_[agent] = at;
  }

  void index_states() {
    layout_.state_of_cell.assign(kind_.size(), -1);
    for (int r = 0; r < layout_.rows; ++r)
      for (int c = 0; c < layout_.cols; ++c)
        if (kind_[static_cast<std::size_t>(r) * layout_.cols + c] != 0) {
          layout_.state_of_cell[static_cast<std::size_t>(r) * layout_.cols + c] = layout_.n_states();
          layout_.cells.push_back({r, c});
          layout_.shaded.push_back(kind_[static_cast<std::size_t>(r) * layout_.cols + c] == 2);
        }
    static constexpr int dr[kNumActions] = {-1, 1, 0, 0};
    static constexpr int dc[kNumActions] = {0, 0, -1, 1};
    for (const Cell& cell : layout_.cells) {
      std::array<int, kNumActions> next{};
      for (int a = 0; a < kNumActions; ++a) next[a] = layout_.state_at(cell.row + dr[a], cell.col + dc[a]);
      layout_.neighbour.push_back(next);
    }
    collect_starts();
  }

  void collect_starts() {
    for (int a = 0; a < kMaxAgents; ++a) {
      if (!header_starts_[a]) continue;
      const GoalSpec& spec = *header_starts_[a];
      if (start_cells_[a]) fail(spec.where, "start of agent " + std::to_string(a + 1) + " given twice: on the map and on a 'start " + std::to_string(a + 1) + "' line");
      if (layout_.state_at(spec.cell.row, spec.cell.col) < 0)
        fail(spec.where, "start of agent " + std::to_string(a + 1) + " at " + describe(spec.cell) + " is on a wall or outside the map");
      start_cells_[a] = spec.cell;
      start_at_[a] = spec.where;
    }
    for (int a = 0; a < kMaxAgents; ++a)
      for (int b = 0; b < a; ++b)
        if (start_cells_[a] && start_cells_[b] && start_cells_[a]->row == start_cells_[b]->row && start_cells_[a]->col == start_cells_[b]->col)
          fail(start_at_[a], "agents " + std::to_string(b + 1) + " and " + std::to_string(a + 1) + " start on the same cell " + describe(*start_cells_[a]));
    int count = 0;
    while (count < kMaxAgents && start_cells_[count]) ++count;
    for (int a = count; a < kMaxAgents; ++a)
      if (start_cells_[a])
        fail(start_at_[a], "missing start of agent " + std::to_string(count + 1) + " (agents are numbered 1..N without gaps)");
    if (count == 0) fail({map_first_line_, 1}, "no agents: the map has no start cell '1'-'9' and no 'start N' line");
    if (declared_agents_ && *declared_agents_ != count)
      fail(declared_agents_at_, "agents: " + std::to_string(*declared_agents_) + " declared but the map has " + std::to_string(count) + " starts");
    for (int a = 0; a < count; ++a) layout_.starts.push_back(layout_.state_at(start_cells_[a]->row, start_cells_[a]->col));
  }

  void apply_thin_walls() {
    for (const auto& wall : thin_walls_) {
      const int s = layout_.state_at(wall.a.row, wall.a.col);
      const int t = layout_.state_at(wall.b.row, wall.b.col);
      if (s < 0 || t < 0) fail(wall.where, "a thin wall must separate two free cells inside the map");
      bool adjacent = false;
      for (int a = 0; a < kNumActions; ++a) {
        if (layout_.neighbour[s][a] == t) { layout_.neighbour[s][a] = -1; adjacent = true; }
        if (layout_.neighbour[t][a] == s) layout_.neighbour[t][a] = -1;
      }
      if (!adjacent) fail(wall.where, "a thin wall must separate two adjacent cells");
    }
  }

  // Goal of each agent, by precedence: 'goal N:' line, 'a'-'i' on the map, 'goals: swapped', 'G'.
  void assign_goals() {
    const int n = layout_.n_agents();
    if (shared_goals_.size() > 1) fail(shared_goals_[1].where, "more than one shared goal 'G'");
    if (goals_swapped_ && n != 2) fail(goals_swapped_at_, "'goals: swapped' needs exactly 2 agents, the map has " + std::to_string(n));
    for (int a = 0; a < kMaxAgents; ++a) {
      if (a >= n && (explicit_goals_[a] || map_goals_[a]))
        fail((explicit_goals_[a] ? explicit_goals_[a] : map_goals_[a])->where, "goal given for agent " + std::to_string(a + 1) + " but the map has " + std::to_string(n) + " agents");
    }
    for (int a = 0; a < n; ++a) {
      std::optional<GoalSpec> spec = explicit_goals_[a] ? explicit_goals_[a] : map_goals_[a];
      if (!spec && goals_swapped_) spec = GoalSpec{*start_cells_[1 - a], goals_swapped_at_};
      if (!spec && !shared_goals_.empty()) spec = shared_goals_[0];
      if (!spec) fail({map_first_line_, 1}, "no goal for agent " + std::to_string(a + 1) + "; expected 'goal " + std::to_string(a + 1) + ": ROW,COL', a map letter, 'goals: swapped' or a shared 'G'");
      const int state = layout_.state_at(spec->cell.row, spec->cell.col);
      if (state < 0) fail(spec->where, "goal of agent " + std::to_string(a + 1) + " at " + describe(spec->cell) + " is on a wall or outside the map");
      layout_.goals.push_back(state);
      goal_at_.push_back(spec->where);
    }
  }

  void check_reachability() {
    for (int a = 0; a < layout_.n_agents(); ++a) {
      if (bfs_distances(layout_, layout_.starts[a])[layout_.goals[a]] < 0)
        fail(goal_at_[a], "goal of agent " + std::to_string(a + 1) + " at " + describe(layout_.cells[layout_.goals[a]]) +
                              " is unreachable from its start " + describe(layout_.cells[layout_.starts[a]]));
    }
  }

  static std::string describe(Cell c) { return "(" + std::to_string(c.row) + "," + std::to_string(c.col) + ")"; }

  struct ThinWall {
    Cell a, b;
    Location where;
  };

  std::string source_;
  std::vector<std::string> lines_;
  std::vector<std::string> map_;
  std::vector<char> kind_;  // 0 wall, 1 free, 2 shaded
  int map_first_line_ = 1;
  Layout layout_;
  std::optional<int> declared_agents_;
  Location declared_agents_at_;
  bool goals_swapped_ = false;
  Location goals_swapped_at_;
  std::array<std::optional<Cell>, kMaxAgents> start_cells_{};
  std::array<Location, kMaxAgents> start_at_{};
  std::array<std::optional<GoalSpec>, kMaxAgents> explicit_goals_{};
  std::array<std::optional<GoalSpec>, kMaxAgents> map_goals_{};
  std::array<std::optional<GoalSpec>, kMaxAgents> header_starts_{};
  std::vector<GoalSpec> shared_goals_;
  std::vector<Location> goal_at_;
  std::vector<ThinWall> thin_walls_;
};

}  // namespace

int Layout::state_at(int row, int col) const {
  if (row < 0 || row >= rows || col < 0 || col >= cols) return -1;
  return state_of_cell[static_cast<std::size_t>(row) * cols + col];
}

Layout parse_layout(const std::string& text, const std::string& source) {
  Layout layout = Parser(text, source).run();
  if (layout.name.empty()) layout.name = stem_of(source);
  return layout;
}

Layout load_layout(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LayoutError("cannot read layout file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_layout(text.str(), path);
}

std::vector<int> bfs_distances(const Layout& layout, int from) {
  std::vector<int> dist(layout.n_states(), -1);
  std::queue<int> frontier;
  dist[from] = 0;
  frontier.push(from);
  while (!frontier.empty()) {
    const int s = frontier.front();
    frontier.pop();
    for (int t : layout.neighbour[s])
      if (t >= 0 && dist[t] < 0) {
        dist[t] = dist[s] + 1;
        frontier.push(t);
      }
  }
  return dist;
}

MatrixRM all_pairs_distances(const Layout& layout) {
  const int n = layout.n_states();
  MatrixRM d(n, n);
  for (int s = 0; s < n; ++s) {
    const std::vector<int> row = bfs_distances(layout, s);
    for (int t = 0; t < n; ++t) d(s, t) = row[t];
  }
  return d;
}

}  // namespace sparsecoord
