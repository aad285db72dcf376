#include "gammarl/envs/tetris/tetris_env.hpp"

#include "gammarl/envs/tetris/render.hpp"

#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <cstring>

namespace gammarl::tetris {
namespace {

// Eight cells at a time: byte value -> eight 0/1 floats, so a row is one or two memcpys.
struct ByteToFloats {
  float values[256][8];
  ByteToFloats() {
    for (int byte = 0; byte < 256; ++byte)
      for (int bit = 0; bit < 8; ++bit) values[byte][bit] = static_cast<float>((byte >> bit) & 1);
  }
};
const ByteToFloats kByteToFloats;

void write_row(uint32_t bits, int width, float* out) {
  for (int col = 0; col < width; col += 8, bits >>= 8)
    std::memcpy(out + col, kByteToFloats.values[bits & 0xFFu],
                sizeof(float) * static_cast<size_t>(std::min(8, width - col)));
}

}  // namespace

TetrisEnv::TetrisEnv(const TetrisRules& rules)
    : Env(Space::box({2, rules.height, rules.width}, 0.0f, 1.0f),
          Space::discrete(num_actions(rules.width)), rules.max_pieces),
      game_(rules) {
  const size_t plane = static_cast<size_t>(rules.height * rules.width);
  spawn_images_.assign(kNumPieces * plane, 0.0f);
  for (int p = 0; p < kNumPieces; ++p) {
    Board empty(rules.width, rules.height, rules.hidden_rows);
    const Piece piece = piece_from_index(p);
    const Placement at = spawn_placement(empty, piece);
    empty.lock(shape(piece, 0), at.x, at.y);
    for (int row = 0; row < rules.height; ++row)
      write_row(
          empty.row_bits(row), rules.width,
          &spawn_images_[p * plane + static_cast<size_t>((rules.height - 1 - row) * rules.width)]);
  }
}

void TetrisEnv::write_observation(std::span<float> observation) const {
  const int width = rules().width, height = rules().height;
  const size_t plane = static_cast<size_t>(height * width);
  float* stack = observation.data();
  for (int row = 0; row < height; ++row)
    write_row(game_.board().row_bits(row), width, stack + (height - 1 - row) * width);
  std::memcpy(stack + plane, &spawn_images_[static_cast<size_t>(game_.current()) * plane],
              sizeof(float) * plane);
}

void TetrisEnv::reset_impl(std::span<float> observation) {
  game_.start(rng());
  last_lines_ = 0;
  write_observation(observation);
}

StepResult TetrisEnv::step_impl(const Action& action, std::span<float> observation) {
  const int actions = num_actions(rules().width);
  if (action.index < 0 || action.index >= actions)
    throw std::out_of_range(fmt::format("tetris: action {} not in [0, {}) (width {})", action.index,
                                        actions, rules().width));
  const PlaceResult placed = game_.place(static_cast<int>(action.index), rng());
  last_lines_ = placed.lines;
  write_observation(observation);
  const TetrisRules& r = rules();
  StepResult result;
  result.reward = r.line_rewards[static_cast<size_t>(placed.lines)] +
                  (placed.game_over ? r.game_over_reward : r.survival_reward);
  result.terminated = placed.game_over;
  return result;
}

void TetrisEnv::save_impl(StateWriter& out) const {
  // Field by field into zeroed bytes laid out as the snapshot (load_impl reads it whole):
  // the struct's padding bytes would otherwise be whatever the stack held, and two
  // identical runs would write different checkpoints.
  using Snapshot = TetrisGame::Snapshot;
  using Generator = PieceGenerator::State;
  const Snapshot from = game_.snapshot();
  std::array<uint8_t, sizeof(Snapshot)> bytes{};
  auto put = [&](size_t offset, const auto& field) {
    std::memcpy(bytes.data() + offset, &field, sizeof field);
  };
  put(offsetof(Snapshot, board), from.board);
  put(offsetof(Snapshot, generator) + offsetof(Generator, bag), from.generator.bag);
  put(offsetof(Snapshot, generator) + offsetof(Generator, left), from.generator.left);
  put(offsetof(Snapshot, current), from.current);
  put(offsetof(Snapshot, last_piece), from.last_piece);
  put(offsetof(Snapshot, last_placement), from.last_placement);
  put(offsetof(Snapshot, game_over), from.game_over);
  put(offsetof(Snapshot, lines_cleared), from.lines_cleared);
  put(offsetof(Snapshot, pieces_placed), from.pieces_placed);
  out.write(bytes);
  out.write(last_lines_);
}

void TetrisEnv::load_impl(StateReader& in) {
  game_.restore(in.read<TetrisGame::Snapshot>());
  last_lines_ = in.read<int>();
}

Image TetrisEnv::render_rgb() const { return render_image(game_); }

void TetrisEnv::write_metrics(std::span<double> values) const {
  values[0] = static_cast<double>(game_.lines_cleared());
  values[1] = static_cast<double>(game_.pieces_placed());
}

}  // namespace gammarl::tetris
