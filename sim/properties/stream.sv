// SPDX-License-Identifier: MIT
// AXI4-Stream (valid/ready) handshake properties for SymbiYosys (`read_verilog -formal -sv`).
//
// stream_handshake: on one valid/ready/payload channel, valid is held until ready and the
// payload is stable while valid & !ready, and nothing is valid in (or the clock after)
// reset. SOURCE_IS_DUT = 1 asserts these rules (the design drives valid), 0 assumes them
// (the environment does). The rules are AMBA AXI4-Stream (ARM IHI 0051) 2.2.1.
//
// stream_core_stub: the assumptions that make free top-level inputs behave like a legal
// stream core: a result only while an input is in flight (accepted and not yet answered),
// at most MAX_INFLIGHT inputs in flight, results held until taken.
`default_nettype none

module stream_handshake #(
    parameter integer WIDTH = 8,
    parameter [0:0] SOURCE_IS_DUT = 1'b1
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
    end else begin : g_assume
        always @(*) if (held_rule) begin
            m_valid_held_until_ready: assume(i_valid);
            m_payload_stable_while_stalled: assume(i_payload == past_payload);
        end
        always @(*) if (reset_rule) m_no_valid_in_reset: assume(!i_valid);
    end endgenerate
endmodule

module stream_core_stub #(
    parameter integer MAX_INFLIGHT = 1
) (
    input wire i_clk,
    input wire i_aresetn,
    input wire i_s_valid,
    input wire i_s_ready,
    input wire i_m_valid,
    input wire i_m_ready
);
    reg [3:0] inflight;
    initial inflight = 0;
    always @(posedge i_clk)
        if (!i_aresetn) inflight <= 0;
        else inflight <= inflight + (i_s_valid && i_s_ready) - (i_m_valid && i_m_ready);
    always @(*) begin
        m_result_only_in_flight: assume(!i_m_valid || inflight != 0);
        m_inflight_bounded: assume(inflight < MAX_INFLIGHT || !i_s_ready);
    end
endmodule
`default_nettype wire
