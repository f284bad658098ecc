#pragma once
// The controller network's configuration (paper text: 6 x 14 x 2 with optional delay lines), with
// the listing's behaviours as named options (docs/model.md, "Differences from the listing").

namespace mightysim {

enum class DelayLines { text, listing };    // listing: the d2 shift bug drops out0(t-2)
enum class BatteryInput { text, listing };  // listing: -1 in coverage, +1 when seeking the charger
enum class IrInput { ir, zero };            // listing: the sixth input is never assigned (0)
enum class RecurrentBuffer { reset, persistent };  // persistent: each network keeps its buffer

struct NetworkConfig {
  int hidden = 14;    // hidden units, >= 1 (text: 6x14x2)
  int delay = 0;      // output delay lines, >= 0 (text: 0, 1 or 2)
  bool bias = false;  // append a constant input 1 (text and listing: no bias)
  DelayLines delay_lines = DelayLines::text;        // listing: listing
  BatteryInput battery_input = BatteryInput::text;  // listing: listing
  IrInput ir_input = IrInput::ir;                   // listing: zero
  RecurrentBuffer buffer = RecurrentBuffer::reset;  // listing: persistent

  // Throws InputError naming the key (network.hidden, network.delay), the value and the rule.
  void validate() const;
};

}  // namespace mightysim
