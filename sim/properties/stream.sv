// SPDX-License-Identifier: MIT
// AXI4-Stream (valid/ready) handshake properties for SymbiYosys (`read_verilog -formal -sv`).
//
// stream_handshake: on one valid/ready/payload channel, valid is held until ready and the
// payload is stable while valid & !ready, and nothing is valid in (or the clock after)
// reset. SOURCE_IS_DUT = 1 asserts these rules (the design drives valid), 0 assumes them
// (the environment does). The rules are AMBA AXI4-Stream (ARM IHI 0051) 2.2.1.
//
// stream_fifo_order: what goes in comes out, once each, in order, unchanged: the beat with
// an arbitrary index N (free, fixed for the run) is recorded at the input, and the output's
// beat N must equal it; at most MAX_FILL beats are inside, no output beat without an input.
//
// stream_chain_invariant, skid_invariant, count_equal: white-box invariants of a block built
// from register stages (skid buffers, shift-register FIFOs), which make stream_fifo_order
// inductive: how many beats each stage holds, and where the tracked beat is.
//
// stream_core_stub: the assumptions that make free top-level inputs behave like a legal
// stream core: a result only while an input is in flight (accepted and not yet answered),
// at most MAX_INFLIGHT inputs in flight, (with IDLE_READY) ready while idle; the results'
// handshake rules are a separate stream_handshake with SOURCE_IS_DUT = 0.
`default_nettype none

module stream_handshake #(
    parameter integer WIDTH = 8,
    parameter [0:0] SOURCE_IS_DUT = 1'b1,
    // 1: (asserted) valid is low in every reset clock too, not only the clock after
    parameter [0:0] RESET_COMB = 1'b0
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_valid,
    input wire             i_ready,
    input wire [WIDTH-1:0] i_payload
);
    reg past_resetn, f_past_valid, past_stall;
    reg [WIDTH-1:0] past_payload;
    initial {past_resetn, f_past_valid, past_stall} = 3'b000;
    always @(posedge i_clk) begin
        past_resetn <= i_aresetn;
        f_past_valid <= 1'b1;
        past_stall <= i_valid && !i_ready;
        past_payload <= i_payload;
    end
    wire held_rule = f_past_valid && past_resetn && i_aresetn && past_stall;
    wire reset_rule = !i_aresetn || (f_past_valid && !past_resetn);
    generate if (SOURCE_IS_DUT) begin : g_assert
        always @(*) if (held_rule) begin
            a_valid_held_until_ready: assert(i_valid);
            a_payload_stable_while_stalled: assert(i_payload == past_payload);
        end
        always @(*) if (f_past_valid && !past_resetn) a_no_valid_after_reset: assert(!i_valid);
        if (RESET_COMB) begin : g_comb
            always @(*) if (!i_aresetn) a_no_valid_in_reset: assert(!i_valid);
        end
    end else begin : g_assume
        always @(*) if (held_rule) begin
            m_valid_held_until_ready: assume(i_valid);
            m_payload_stable_while_stalled: assume(i_payload == past_payload);
        end
        always @(*) if (reset_rule) m_no_valid_in_reset: assume(!i_valid);
    end endgenerate
endmodule

module stream_core_stub #(
    parameter integer MAX_INFLIGHT = 1,
    // 1: the core is ready whenever nothing is in flight (true of the fuzzy and Hopfield
    // cores; a one-at-a-time bus top relies on it: its input words are not latched)
    parameter [0:0] IDLE_READY = 1'b0
) (
    input wire i_clk,
    input wire i_aresetn,
    input wire i_s_valid,
    input wire i_s_ready,
    input wire i_m_valid,
    input wire i_m_ready,
    output reg [3:0] inflight
);
    initial inflight = 0;
    always @(posedge i_clk)
        if (!i_aresetn) inflight <= 0;
        else inflight <= inflight + (i_s_valid && i_s_ready) - (i_m_valid && i_m_ready);
    always @(*) begin
        m_result_only_in_flight: assume(!i_m_valid || inflight != 0);
        m_inflight_bounded: assume(inflight < MAX_INFLIGHT || !i_s_ready);
        if (IDLE_READY && i_aresetn && inflight == 0) m_ready_when_idle: assume(i_s_ready);
        // what the assumptions imply (states the induction may start from)
        a_inflight_bounded: assert(inflight <= MAX_INFLIGHT);
    end
endmodule

module stream_fifo_order #(
    parameter integer WIDTH = 8,
    parameter integer MAX_FILL = 2  // at most 14
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_in_valid,
    input wire             i_in_ready,
    input wire [WIDTH-1:0] i_in_payload,
    input wire             i_out_valid,
    input wire             i_out_ready,
    input wire [WIDTH-1:0] i_out_payload,
    // for stream_chain_invariant: beats inside, index of the tracked beat from the output
    // (>= o_fill: not inside), whether and what was recorded
    output wire [3:0]       o_fill,
    output wire [3:0]       o_pos,
    output wire             o_have,
    output wire [WIDTH-1:0] o_payload
);
    reg [3:0] in_count, out_count;
    wire take_in = i_in_valid && i_in_ready && i_aresetn;
    wire take_out = i_out_valid && i_out_ready && i_aresetn;
    wire [3:0] fill = in_count - out_count;
    initial {in_count, out_count} = 8'h00;
    always @(posedge i_clk)
        if (!i_aresetn) {in_count, out_count} <= 8'h00;
        else begin
            in_count <= in_count + take_in;
            out_count <= out_count + take_out;
        end
    // the beat of an arbitrary index (the solver picks it): its payload at the input, and
    // at the output the beat of the same index must carry it; as the index is free, this
    // holds for every beat (one slot instead of a scoreboard: BMC stays fast)
    (* anyconst *) reg [3:0] f_index;
    reg [WIDTH-1:0] f_payload;
    reg f_have;
    initial f_have = 1'b0;
    always @(posedge i_clk)
        if (!i_aresetn) f_have <= 1'b0;
        else if (take_in && in_count == f_index) begin
            f_have <= 1'b1;
            f_payload <= i_in_payload;
        end
    always @(*) if (i_aresetn) begin
        a_fill_bounded: assert(fill <= MAX_FILL);
        if (i_out_valid) a_no_output_without_input: assert(fill != 0);
        if (i_out_valid && out_count == f_index)
            a_output_in_order_unchanged: assert(f_have && i_out_payload == f_payload);
    end
    assign o_fill = fill;
    assign o_pos = f_index - out_count;
    assign o_have = f_have;
    assign o_payload = f_payload;
    always @(*) if (i_aresetn) begin
        c_full: cover(fill == MAX_FILL);
        c_through: cover(take_out && out_count == 3);
    end
endmodule
// N register slots in stream order, slot 0 nearest the output; i_slot_valid[k] says slot k
// holds a beat. The beats inside (o_fill of stream_fifo_order) are the valid slots, and the
// tracked beat (index o_pos from the output) sits in the o_pos-th valid slot, unchanged.
module stream_chain_invariant #(
    parameter integer N = 2,
    parameter integer WIDTH = 1
) (
    input wire [N-1:0]       i_slot_valid,
    input wire [N*WIDTH-1:0] i_slot_payload,
    input wire [3:0]         i_fill,
    input wire [3:0]         i_pos,
    input wire               i_have,
    input wire [WIDTH-1:0]   i_payload
);
    integer k;
    reg [3:0] count;
    reg tracked_ok;
    always @(*) begin
        count = 0;
        tracked_ok = 1'b1;
        for (k = 0; k < N; k = k + 1)
            if (i_slot_valid[k]) begin
                if (count == i_pos)
                    tracked_ok = tracked_ok && i_have
                        && i_slot_payload[k*WIDTH +: WIDTH] == i_payload;
                count = count + 1;
            end
    end
    always @(*) begin
        a_chain_holds_fill: assert(count == i_fill);
        a_chain_holds_tracked_beat: assert(tracked_ok);
    end
endmodule

// a skid buffer (hw/skid.py): a beat in the skid register implies one in the output register,
// and the input is not ready while the skid register is full
module skid_invariant (
    input wire i_in_ready,
    input wire i_out_valid,
    input wire i_skid_valid
);
    always @(*) if (i_skid_valid) begin
        a_skid_behind_output: assert(i_out_valid);
        a_skid_full_not_ready: assert(!i_in_ready);
    end
endmodule

module count_equal #(
    parameter integer WIDTH = 4
) (
    input wire [WIDTH-1:0] i_a,
    input wire [WIDTH-1:0] i_b
);
    always @(*) a_count_equal: assert(i_a == i_b);
endmodule
`default_nettype wire
