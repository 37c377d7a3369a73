// A grid-world map: free cells, walls, thin walls between cells, shaded cells, and each
// agent's start and goal. Parsed from the plain-text layout format (docs/layouts.md).
#pragma once

#include "sparsecoord/errors.hpp"
#include "sparsecoord/types.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace sparsecoord {

// Largest map (rows x cols, walls included) the parser accepts: 4096 x 4096.
constexpr std::size_t kMaxLayoutCells = std::size_t{1} << 24;

// Where agents can collide: in any cell, or only in shaded cells.
enum class CollisionScope { Anywhere, Shaded };

// Any problem with a layout file or text: one that cannot be read (the message names the
// file), or a malformed one (the message names the source, line and column). An InputError,
// so a ValueError in Python.
class LayoutError : public InputError {
 public:
  using InputError::InputError;
};

struct Cell {
  int row = 0;
  int col = 0;
};

struct Layout {
  std::string name;
  std::string provenance;
  std::string source;  // file name or "<string>", used in error messages
  bool faithful = false;
  int rows = 0;
  int cols = 0;
  double goal_reward = 20.0;
  CollisionScope collisions = CollisionScope::Anywhere;

  // Local states are the free cells in row-major order.
  std::vector<Cell> cells;                     // cell of each state
  std::vector<int> state_of_cell;              // rows*cols, -1 on walls
  std::vector<unsigned char> shaded;           // per state
  std::vector<std::array<int, kNumActions>> neighbour;  // per state and action; -1 if blocked
  std::vector<int> starts;                     // per agent: state index
  std::vector<int> goals;                      // per agent: state index

  int n_agents() const { return static_cast<int>(starts.size()); }
  int n_states() const { return static_cast<int>(cells.size()); }
  int state_at(int row, int col) const;  // -1 when outside or on a wall
};

// Parses the layout format; `source` names the text in error messages. LayoutError when the
// text is malformed.
Layout parse_layout(const std::string& text, const std::string& source = "<string>");

// Reads and parses a layout file. LayoutError when it cannot be read or is malformed.
Layout load_layout(const std::string& path);

// Breadth-first distances (in moves) from `from` to every state; -1 where unreachable.
std::vector<int> bfs_distances(const Layout& layout, int from);

// All-pairs move distances, n_states x n_states; -1 where unreachable.
MatrixRM all_pairs_distances(const Layout& layout);

}  // namespace sparsecoord
