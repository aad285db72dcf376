#include "gammarl/envs/tetris/game.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "tetris_test_util.hpp"

namespace gammarl::tetris {
namespace {

using testing::cells;
using testing::draw;
using testing::picture;
using Cells = std::vector<std::pair<int, int>>;

Cells sorted(Cells c) {
  std::sort(c.begin(), c.end());
  return c;
}

TEST(Game, PiecesSpawnAtTheGuidelineColumnsInTheTopRows) {
  const Board board(10, 20, 2);
  EXPECT_EQ(sorted(cells(Piece::I, spawn_placement(board, Piece::I))),
            (Cells{{3, 19}, {4, 19}, {5, 19}, {6, 19}}));
  EXPECT_EQ(sorted(cells(Piece::O, spawn_placement(board, Piece::O))),
            (Cells{{4, 18}, {4, 19}, {5, 18}, {5, 19}}));
  EXPECT_EQ(sorted(cells(Piece::T, spawn_placement(board, Piece::T))),
            (Cells{{3, 18}, {4, 18}, {4, 19}, {5, 18}}));
  EXPECT_EQ(sorted(cells(Piece::J, spawn_placement(board, Piece::J))),
            (Cells{{3, 18}, {3, 19}, {4, 18}, {5, 18}}));
}

TEST(Game, HardDropOnAnEmptyBoardLandsOnTheFloor) {
  const Board board(10, 20, 2);
  const Placement at = execute_action(board, Piece::O, make_action(0, 0, 10));
  EXPECT_EQ(sorted(cells(Piece::O, at)), (Cells{{4, 0}, {4, 1}, {5, 0}, {5, 1}}));
  const Placement vertical = execute_action(board, Piece::I, make_action(1, 0, 10));
  EXPECT_EQ(sorted(cells(Piece::I, vertical)), (Cells{{5, 0}, {5, 1}, {5, 2}, {5, 3}}));
}

TEST(Game, HardDropLandsOnTheHighestCellBelow) {
  Board board(10, 20, 2);
  board.set_cell(5, 6, true);  // under the O's right column
  board.set_cell(4, 2, true);
  const Placement at = execute_action(board, Piece::O, make_action(0, 0, 10));
  EXPECT_EQ(sorted(cells(Piece::O, at)), (Cells{{4, 7}, {4, 8}, {5, 7}, {5, 8}}));
  // T pointing down: its lowest cell (the stem) catches first.
  Board flat(10, 20, 2);
  draw(flat, {"####.#####"});
  const Placement t =
      execute_action(flat, Piece::T, make_action(2, 0, 10));  // stem over the gap in column 4
  EXPECT_EQ(sorted(cells(Piece::T, t)), (Cells{{3, 1}, {4, 0}, {4, 1}, {5, 1}}));
}

TEST(Game, ShiftsStopAtTheWalls) {
  const Board board(10, 20, 2);
  // Horizontal I spawns at columns 3-6: three moves reach either wall, the fourth is blocked.
  EXPECT_EQ(sorted(cells(Piece::I, execute_action(board, Piece::I, make_action(0, -4, 10)))),
            (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  EXPECT_EQ(sorted(cells(Piece::I, execute_action(board, Piece::I, make_action(0, 4, 10)))),
            (Cells{{6, 0}, {7, 0}, {8, 0}, {9, 0}}));
  // T at columns 3-5: -3 reaches column 0, +4 reaches 7-9.
  EXPECT_EQ(execute_action(board, Piece::T, make_action(0, -4, 10)).x, 0);
  EXPECT_EQ(execute_action(board, Piece::T, make_action(0, -3, 10)).x, 0);
  EXPECT_EQ(execute_action(board, Piece::T, make_action(0, 4, 10)).x, 7);
  EXPECT_EQ(execute_action(board, Piece::T, make_action(0, 2, 10)).x, 5);
}

TEST(Game, ShiftsStopAtTheStack) {
  Board board(10, 20, 2);
  for (int row = 0; row < 19; ++row)
    board.set_cell(1, row, true);  // a tower in column 1, up to row 18
  // The T's bottom row (row 18) cannot pass column 1: it stops with its left cell in column 2.
  const Placement at = execute_action(board, Piece::T, make_action(0, -4, 10));
  EXPECT_EQ(at.x, 2);
  EXPECT_EQ(sorted(cells(Piece::T, at)), (Cells{{2, 0}, {3, 0}, {3, 1}, {4, 0}}));
}

TEST(Game, RotationBlockedByTheStackStopsRotating) {
  Board board(10, 20, 2);
  board.set_cell(4, 17, true);  // where T's first clockwise state puts its stem
  const Placement at = execute_action(board, Piece::T, make_action(1, 0, 10));
  EXPECT_EQ(at.rotation, 0);
  // Rotation 2 is blocked at the first turn too: the piece stays in its spawn state.
  EXPECT_EQ(execute_action(board, Piece::T, make_action(2, 0, 10)).rotation, 0);
  const Board empty(10, 20, 2);
  EXPECT_EQ(execute_action(empty, Piece::T, make_action(3, 0, 10)).rotation, 3);
}

// Every board a piece can make on an empty board: each rotation state at each column where
// it fits, dropped to the floor. Placements are compared by their cells, so I, S and Z states
// that cover the same cells count once.
std::set<Cells> possible_placements(const Board& board, Piece piece) {
  std::set<Cells> possible;
  for (int r = 0; r < kNumRotations; ++r)
    for (int x = -3; x < board.width(); ++x)
      if (!board.collides(shape(piece, r), x, 10))
        possible.insert(sorted(cells(piece, {r, x, board.drop_row(shape(piece, r), x, 10)})));
  return possible;
}

// The placements the compound actions of the board's width give.
std::set<Cells> reached_placements(const Board& board, Piece piece) {
  std::set<Cells> reached;
  for (int a = 0; a < num_actions(board.width()); ++a)
    reached.insert(sorted(cells(piece, execute_action(board, piece, a))));
  return reached;
}

// Shifts of -4..+4 from the Guideline spawn reach every placement on a 10-wide board but
// three: T, J and L pointing left against the right wall (their box would need 5 moves).
// docs/tetris.md records this consequence of the seed's 9 shifts.
TEST(Game, EveryPlacementOnAnEmptyBoardIsReachableButThreeAtTheRightWall) {
  const Board board(10, 20, 2);
  for (int p = 0; p < kNumPieces; ++p) {
    const Piece piece = piece_from_index(p);
    const std::set<Cells> reached = reached_placements(board, piece);
    const std::set<Cells> possible = possible_placements(board, piece);
    std::vector<Cells> missing;
    for (const Cells& c : possible)
      if (!reached.contains(c)) missing.push_back(c);
    for (const Cells& c : reached) EXPECT_TRUE(possible.contains(c));
    const bool points_left_piece = piece == Piece::T || piece == Piece::J || piece == Piece::L;
    ASSERT_EQ(missing.size(), points_left_piece ? 1u : 0u) << piece_letter(piece);
    if (points_left_piece) {
      EXPECT_EQ(missing[0], sorted(cells(piece, {3, 8, board.drop_row(shape(piece, 3), 8, 10)})));
    }
  }
}

// Issue 33, defect 6: with the seed's 9 shifts a board wider than 10 kept its outer columns
// out of reach. Every other allowed width reaches every placement (width 10 keeps the seed's
// action set: the test above).
TEST(Game, EveryPlacementIsReachableAtEveryOtherWidth) {
  for (int width = kMinWidth; width <= kMaxWidth; ++width) {
    if (width == 10) continue;
    const Board board(width, 20, 2);
    for (int p = 0; p < kNumPieces; ++p) {
      const Piece piece = piece_from_index(p);
      const std::set<Cells> possible = possible_placements(board, piece);
      const std::set<Cells> reached = reached_placements(board, piece);
      std::string missing;  // leftmost column of each unreachable placement
      for (const Cells& c : possible)
        if (!reached.contains(c)) {
          missing += ' ';
          missing += std::to_string(c.front().first);
        }
      EXPECT_EQ(missing, "") << "width " << width << ", " << piece_letter(piece)
                             << ": placements with these leftmost columns are unreachable";
      for (const Cells& c : reached) EXPECT_TRUE(possible.contains(c)) << "width " << width;
    }
  }
}

// Up to width 10 the actions are the seed's 36 with their indices (a = 9 r + s + 4): saved
// runs, recordings and the decisive study depend on them. Wider boards have 4 x width.
TEST(Game, ActionsAreTheSeeds36UpToWidth10AndFourPerColumnBeyond) {
  for (int width = kMinWidth; width <= kMaxWidth; ++width) {
    ASSERT_EQ(num_actions(width), width <= 10 ? 36 : 4 * width) << width;
    std::set<std::pair<int, int>> seen;
    for (int a = 0; a < num_actions(width); ++a) {
      const int r = action_rotation(a, width), s = action_shift(a, width);
      if (width <= 10) {
        EXPECT_EQ(r, a / 9) << width << " " << a;
        EXPECT_EQ(s, a % 9 - 4) << width << " " << a;
      }
      EXPECT_TRUE(r >= 0 && r < kNumRotations) << width << " " << a;
      EXPECT_EQ(make_action(r, s, width), a) << width << " " << a;
      seen.insert({r, s});
    }
    EXPECT_EQ(seen.size(), static_cast<size_t>(num_actions(width))) << width;
    // Shifts are a contiguous range around 0, at most one column wider on the right.
    EXPECT_EQ(action_shift(num_actions(width) - 1, width) + action_shift(0, width),
              width <= 10 || width % 2 == 1 ? 0 : 1)
        << width;
  }
}

TEST(Game, LockClearsFullRowsAndDropsTheRest) {
  Board board(10, 20, 2);
  draw(board, {"#.........", "#########.", "#########.", ".########.", "#########."});
  // Vertical I in column 9 (rotation 1, box column 2 from x = 3, shifted +4): rows 0-3.
  const Placement at = execute_action(board, Piece::I, make_action(1, 4, 10));
  EXPECT_EQ(board.lock(shape(Piece::I, at.rotation), at.x, at.y), 3);
  EXPECT_EQ(picture(board, 3),
            (std::vector<std::string>{"..........", "#.........", ".#########"}));
}

TEST(Game, BagGeneratorDealsEachPieceOncePerSeven) {
  PieceGenerator generator(Generator::bag7);
  Rng rng(5);
  std::vector<int> first_bags;
  for (int bag = 0; bag < 200; ++bag) {
    std::set<int> seen;
    for (int i = 0; i < kNumPieces; ++i) {
      const int p = static_cast<int>(generator.next(rng));
      seen.insert(p);
      if (bag < 2) first_bags.push_back(p);
    }
    ASSERT_EQ(seen.size(), 7u) << "bag " << bag;
  }
  EXPECT_NE(std::vector<int>(first_bags.begin(), first_bags.begin() + 7),
            std::vector<int>(first_bags.begin() + 7, first_bags.end()));  // bags are shuffled
}

TEST(Game, UniformGeneratorIsRoughlyUniform) {
  PieceGenerator generator(Generator::uniform);
  Rng rng(11);
  int counts[kNumPieces] = {};
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[static_cast<int>(generator.next(rng))];
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 22.5);  // chi-square, 6 degrees of freedom, p = 0.001
}

}  // namespace
}  // namespace gammarl::tetris
