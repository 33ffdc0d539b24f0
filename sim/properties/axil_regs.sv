// SPDX-License-Identifier: MIT
// Register model of an AXI4-Lite register file, seen from the bus (and from the core side
// for results): one watcher tracks the current write and read, and one small module per
// register checks what a read returns. It follows one write and one read at a time (the
// slave's outstanding bound, F_MAXOUT = 1, is asserted by axil_slave_props; a new request in
// the clock the previous response is taken is fine). Addresses decode by WORD
// (addr[AW-1:2]): every byte address of a word is the word.
//
// A read is checked in every clock its response is on the bus (RVALID), which is the same as
// checking it when taken (RDATA is held, axil_slave_props) and keeps the check inductive. A
// read is "clean" when no write was open between the clock its address was taken and now,
// and "quiet" when no core result arrived in that window; a bus-level model whose register
// may legally change in the window checks only clean (and quiet) reads. A write is "issued" in the clock that completes
// its second handshake (AW or W); models update at the end of that clock.
`default_nettype none

module axil_watch #(
    parameter integer AW = 12,
    // 1: the slave takes AW and W in the same clock and answers each request in the next
    // clock (octofuzz.hw.axil_regfile): assert what that means for the watcher's state (a
    // white-box invariant for k-induction of a model built on the watcher)
    parameter [0:0] F_OPT_TOGETHER = 1'b0
) (
    input wire          i_clk,
    input wire          i_aresetn,
    input wire [AW-1:0] i_awaddr,
    input wire          i_awvalid,
    input wire          i_awready,
    input wire [31:0]   i_wdata,
    input wire [3:0]    i_wstrb,
    input wire          i_wvalid,
    input wire          i_wready,
    input wire          i_bvalid,
    input wire          i_bready,
    input wire [AW-1:0] i_araddr,
    input wire          i_arvalid,
    input wire          i_arready,
    input wire          i_rvalid,
    input wire          i_rready,
    input wire          i_result,      // the core delivered a result in this clock
    output wire         o_wr_issue,    // the write's second handshake is in this clock
    output wire [AW-1:0] o_wr_addr,
    output wire [31:0]  o_wr_data,
    output wire [3:0]   o_wr_strb,
    output wire         o_wr_active,   // a write is between its first handshake and B
    output wire         o_ar_hs,       // read address taken in this clock
    output wire         o_rd_show,     // the read's response is on the bus (RVALID)
    output wire [AW-1:0] o_rd_addr,
    output wire         o_rd_clean,
    output wire         o_rd_quiet,
    output reg          f_past_ok      // previous and this clock out of reset
);
    wire aw_hs = i_awvalid && i_awready && i_aresetn;
    wire w_hs  = i_wvalid && i_wready && i_aresetn;
    wire b_hs  = i_bvalid && i_bready && i_aresetn;
    wire ar_hs = i_arvalid && i_arready && i_aresetn;
    wire r_hs  = i_rvalid && i_rready && i_aresetn;

    reg past_resetn;
    initial past_resetn = 1'b0;
    always @(posedge i_clk) past_resetn <= i_aresetn;
    always @(*) f_past_ok = past_resetn && i_aresetn;

    // ---- the write: its address and data, from their handshakes to its issue
    reg aw_have, w_have, wr_open;
    reg [AW-1:0] aw_q;
    reg [31:0] w_q;
    reg [3:0] s_q;
    initial {aw_have, w_have, wr_open} = 3'b000;
    always @(posedge i_clk)
        if (!i_aresetn) {aw_have, w_have} <= 2'b00;
        else if (o_wr_issue) {aw_have, w_have} <= 2'b00;
        else begin
            if (aw_hs) begin aw_have <= 1'b1; aw_q <= i_awaddr; end
            if (w_hs) begin w_have <= 1'b1; w_q <= i_wdata; s_q <= i_wstrb; end
        end
    // a write is open from its first handshake to its response
    always @(posedge i_clk)
        if (!i_aresetn) wr_open <= 1'b0;
        else if (aw_hs || w_hs) wr_open <= 1'b1;
        else if (b_hs) wr_open <= 1'b0;
    assign o_wr_issue = (aw_hs || aw_have) && (w_hs || w_have);
    assign o_wr_addr = aw_hs ? i_awaddr : aw_q;
    assign o_wr_data = w_hs ? i_wdata : w_q;
    assign o_wr_strb = w_hs ? i_wstrb : s_q;
    assign o_wr_active = wr_open || aw_hs || w_hs;

    // ---- the read: its address from AR to R (a new AR may come in the clock R is taken)
    reg rd_have, clean_q, quiet_q;
    reg [AW-1:0] ar_q;
    initial rd_have = 1'b0;
    always @(posedge i_clk)
        if (!i_aresetn) rd_have <= 1'b0;
        else if (ar_hs) begin
            rd_have <= 1'b1;
            ar_q <= i_araddr;
            clean_q <= !o_wr_active;
            quiet_q <= !i_result;
        end else begin
            if (r_hs) rd_have <= 1'b0;
            if (o_wr_active) clean_q <= 1'b0;
            if (i_result) quiet_q <= 1'b0;
        end
    assign o_ar_hs = ar_hs;
    assign o_rd_show = i_rvalid && i_aresetn && rd_have;
    assign o_rd_addr = ar_q;
    assign o_rd_clean = clean_q && !o_wr_active;
    assign o_rd_quiet = quiet_q && !i_result;
    generate if (F_OPT_TOGETHER) begin : g_together
        always @(*) begin
            a_watch_no_half_write: assert(!aw_have && !w_have);
            if (i_aresetn) begin
                a_watch_write_open_is_bvalid: assert(wr_open == i_bvalid);
                a_watch_read_open_is_rvalid: assert(rd_have == i_rvalid);
            end
        end
    end endgenerate
endmodule

// A word with rw bits MASK (WSTRB honoured per byte) and bits ZERO that read 0.
module axil_rw_word #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter [31:0] MASK = 32'hFFFF_FFFF,
    parameter [31:0] ZERO = 32'h0,
    parameter [31:0] RESET = 32'h0
) (
    input wire          i_clk,
    input wire          i_aresetn,
    input wire          i_wr_issue,
    input wire [AW-1:0] i_wr_addr,
    input wire [31:0]   i_wr_data,
    input wire [3:0]    i_wr_strb,
    input wire          i_rd_show,
    input wire [AW-1:0] i_rd_addr,
    input wire          i_rd_clean,
    input wire [31:0]   i_rdata,
    input wire          i_past_ok,
    output wire [31:0]  o_shadow       // the modelled word (rw bits), for white-box invariants
);
    wire [31:0] bytes = {{8{i_wr_strb[3]}}, {8{i_wr_strb[2]}}, {8{i_wr_strb[1]}}, {8{i_wr_strb[0]}}};
    reg [31:0] shadow;
    initial shadow = RESET;
    assign o_shadow = shadow;
    always @(posedge i_clk)
        if (!i_aresetn) shadow <= RESET;
        else if (i_wr_issue && i_wr_addr[AW-1:2] == ADDR[AW-1:2])
            shadow <= ((shadow & ~bytes) | (i_wr_data & bytes)) & MASK;
    always @(*) if (i_past_ok && i_rd_show && i_rd_clean && i_rd_addr[AW-1:2] == ADDR[AW-1:2]) begin
        a_rw_reads_written_bytes: assert((i_rdata & MASK) == shadow);
        a_rw_reserved_bits_zero: assert((i_rdata & ZERO) == 0);
    end
endmodule

// A constant read-only word.
module axil_ro_const #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter [31:0] VALUE = 0
) (
    input wire          i_rd_show,
    input wire [AW-1:0] i_rd_addr,
    input wire [31:0]   i_rdata,
    input wire          i_past_ok
);
    always @(*) if (i_past_ok && i_rd_show && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_ro_constant: assert(i_rdata == VALUE);
endmodule

// A read-only word that holds the last result the core delivered: bits [WIDTH-1:0] are the
// value, the bits above it are its sign (SIGNED) or zero.
module axil_ro_result #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter integer WIDTH = 8,
    parameter [0:0] SIGNED = 1'b0
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_result,
    input wire [WIDTH-1:0] i_value,
    input wire             i_rd_show,
    input wire [AW-1:0]    i_rd_addr,
    input wire             i_rd_quiet,
    input wire [31:0]      i_rdata,
    input wire             i_past_ok,
    output wire            o_have,     // a result was delivered since reset
    output wire [WIDTH-1:0] o_shadow   // the last one
);
    reg have;
    reg [WIDTH-1:0] shadow;
    initial have = 1'b0;
    assign o_have = have;
    assign o_shadow = shadow;
    always @(posedge i_clk)
        if (!i_aresetn) have <= 1'b0;
        else if (i_result) begin have <= 1'b1; shadow <= i_value; end
    wire [31:0] want = SIGNED ? {{(32 - WIDTH){shadow[WIDTH-1]}}, shadow}
                              : {{(32 - WIDTH){1'b0}}, shadow};
    always @(*) if (i_past_ok && have && i_rd_show && i_rd_quiet
                    && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_ro_reads_core_result: assert(i_rdata == want);
endmodule

// DONE (w1c, set by a core result), its interrupt, and the START that runs the core.
// A result is "lost" if a clear issued in the SAME clock or earlier wipes it: only a clear
// issued after the result may. START (also documented to clear DONE) is modelled as a clear.
module axil_done_model #(
    parameter integer AW = 12,
    parameter [AW-1:0] STATUS_ADDR = 0,
    parameter integer DONE_BIT = 1,
    parameter [AW-1:0] CTRL_ADDR = 0,
    parameter integer START_BIT = 0,
    parameter integer IRQ_EN_BIT = 1
) (
    input wire          i_clk,
    input wire          i_aresetn,
    input wire          i_result,
    input wire          i_wr_issue,
    input wire [AW-1:0] i_wr_addr,
    input wire [31:0]   i_wr_data,
    input wire [3:0]    i_wr_strb,
    input wire          i_wr_active,
    input wire          i_rd_show,
    input wire [AW-1:0] i_rd_addr,
    input wire          i_rd_clean,
    input wire          i_rd_quiet,
    input wire [31:0]   i_rdata,
    input wire          i_irq,
    input wire          i_past_ok,
    output wire         o_pending,     // the model's state, for white-box invariants
    output wire         o_cleared,
    output wire         o_irq_en
);
    wire to_status = i_wr_issue && i_wr_addr[AW-1:2] == STATUS_ADDR[AW-1:2];
    wire to_ctrl = i_wr_issue && i_wr_addr[AW-1:2] == CTRL_ADDR[AW-1:2];
    wire clear = to_status && i_wr_strb[DONE_BIT / 8] && i_wr_data[DONE_BIT];
    wire start = to_ctrl && i_wr_strb[START_BIT / 8] && i_wr_data[START_BIT];
    reg pending;   // a result arrived and no clear (or START) was issued after it
    reg cleared;   // a clear was issued and no result arrived since
    reg irq_en;
    initial {pending, cleared, irq_en} = 3'b000;
    assign {o_pending, o_cleared, o_irq_en} = {pending, cleared, irq_en};
    always @(posedge i_clk)
        if (!i_aresetn) {pending, cleared, irq_en} <= 3'b000;
        else begin
            if (i_result) pending <= 1'b1;
            else if (clear || start) pending <= 1'b0;
            if (i_result) cleared <= 1'b0;
            else if (clear) cleared <= 1'b1;
            if (to_ctrl && i_wr_strb[IRQ_EN_BIT / 8]) irq_en <= i_wr_data[IRQ_EN_BIT];
        end
    wire status_read = i_past_ok && i_rd_show && i_rd_clean && i_rd_quiet
                       && i_rd_addr[AW-1:2] == STATUS_ADDR[AW-1:2];
    always @(*) if (status_read) begin
        if (pending) a_done_never_lost: assert(i_rdata[DONE_BIT]);
        if (cleared) a_done_w1c_clears: assert(!i_rdata[DONE_BIT]);
    end
    always @(*) if (i_past_ok && !i_wr_active) begin
        if (pending && irq_en) a_irq_on_done: assert(i_irq);
        if (cleared || !irq_en) a_no_irq_without_done: assert(!i_irq);
    end
endmodule

// Responses: OKAY on a mapped word, UNMAPPED_RESP elsewhere; unmapped words read 0 when
// they answer OKAY. MAPPED has one bit per word of the 2^AW-byte space.
module axil_resp_model #(
    parameter integer AW = 12,
    parameter [(1 << (AW - 2)) - 1:0] MAPPED = 0,
    parameter [1:0] UNMAPPED_RESP = 2'b00
) (
    input wire          i_clk,
    input wire          i_aresetn,
    input wire          i_wr_issue,
    input wire [AW-1:0] i_wr_addr,
    input wire          i_bvalid,
    input wire          i_bready,
    input wire [1:0]    i_bresp,
    input wire          i_rd_show,
    input wire [AW-1:0] i_rd_addr,
    input wire [31:0]   i_rdata,
    input wire [1:0]    i_rresp,
    input wire          i_past_ok
);
    reg [AW-1:0] wa;
    reg w_have;
    initial w_have = 1'b0;
    always @(posedge i_clk)
        if (!i_aresetn) w_have <= 1'b0;
        else if (i_wr_issue) begin w_have <= 1'b1; wa <= i_wr_addr; end
        else if (i_bvalid && i_bready) w_have <= 1'b0;
    wire w_mapped = MAPPED[wa[AW-1:2]];
    wire r_mapped = MAPPED[i_rd_addr[AW-1:2]];
    always @(*) if (i_past_ok && i_bvalid && w_have)
        a_bresp_as_documented: assert(i_bresp == (w_mapped ? 2'b00 : UNMAPPED_RESP));
    always @(*) if (i_past_ok && i_rd_show) begin
        a_rresp_as_documented: assert(i_rresp == (r_mapped ? 2'b00 : UNMAPPED_RESP));
        if (!r_mapped && UNMAPPED_RESP == 2'b00) a_unmapped_reads_zero: assert(i_rdata == 0);
    end
endmodule

// ---- field models of the register file (octofuzz.hw.axil_regfile), one per field of the map. The
// hardware ports of the file are free inputs of the formal top: `i_port` is the field's
// port (ro: the hardware value; rw/w1s/w1c: the file's output), `i_set` / `i_clr` the
// event's hardware set / clear inputs. LSB/WIDTH place the field in its word.

// rw: the port holds the written bytes (WSTRB per byte lane) and a read returns them.
module axil_field_rw #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter integer LSB = 0,
    parameter integer WIDTH = 1,
    parameter [WIDTH-1:0] RESET = 0
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_wr_issue,
    input wire [AW-1:0]    i_wr_addr,
    input wire [31:0]      i_wr_data,
    input wire [3:0]       i_wr_strb,
    input wire             i_ar_hs,
    input wire             i_rd_show,
    input wire [AW-1:0]    i_rd_addr,
    input wire [31:0]      i_rdata,
    input wire             i_past_ok,
    input wire [WIDTH-1:0] i_port
);
    wire [31:0] lanes = {{8{i_wr_strb[3]}}, {8{i_wr_strb[2]}}, {8{i_wr_strb[1]}}, {8{i_wr_strb[0]}}};
    wire [WIDTH-1:0] sel = lanes[LSB +: WIDTH];
    reg [WIDTH-1:0] shadow;
    initial shadow = RESET;
    always @(posedge i_clk)
        if (!i_aresetn) shadow <= RESET;
        else if (i_wr_issue && i_wr_addr[AW-1:2] == ADDR[AW-1:2])
            shadow <= (shadow & ~sel) | (i_wr_data[LSB +: WIDTH] & sel);
    always @(*) if (i_past_ok) a_rw_port_holds_written_bytes: assert(i_port == shadow);
    reg [WIDTH-1:0] seen;  // the value of the clock the read address was taken
    always @(posedge i_clk) if (i_ar_hs) seen <= shadow;
    always @(*) if (i_past_ok && i_rd_show && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_rw_reads_written_bytes: assert(i_rdata[LSB +: WIDTH] == seen);
endmodule

// ro: a read returns the port's value of the clock its address was taken.
module axil_field_ro #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter integer LSB = 0,
    parameter integer WIDTH = 1
) (
    input wire             i_clk,
    input wire             i_ar_hs,
    input wire             i_rd_show,
    input wire [AW-1:0]    i_rd_addr,
    input wire [31:0]      i_rdata,
    input wire             i_past_ok,
    input wire [WIDTH-1:0] i_port
);
    reg [WIDTH-1:0] seen;
    always @(posedge i_clk) if (i_ar_hs) seen <= i_port;
    always @(*) if (i_past_ok && i_rd_show && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_ro_reads_hardware_value: assert(i_rdata[LSB +: WIDTH] == seen);
endmodule

// w1s: reads 0; the port pulses the written 1s (strobed lanes) in the clock after the write.
module axil_field_w1s #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter integer LSB = 0,
    parameter integer WIDTH = 1
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_wr_issue,
    input wire [AW-1:0]    i_wr_addr,
    input wire [31:0]      i_wr_data,
    input wire [3:0]       i_wr_strb,
    input wire             i_rd_show,
    input wire [AW-1:0]    i_rd_addr,
    input wire [31:0]      i_rdata,
    input wire             i_past_ok,
    input wire [WIDTH-1:0] i_port
);
    wire [31:0] lanes = {{8{i_wr_strb[3]}}, {8{i_wr_strb[2]}}, {8{i_wr_strb[1]}}, {8{i_wr_strb[0]}}};
    reg [WIDTH-1:0] want;
    initial want = 0;
    always @(posedge i_clk)
        if (!i_aresetn) want <= 0;
        else if (i_wr_issue && i_wr_addr[AW-1:2] == ADDR[AW-1:2])
            want <= i_wr_data[LSB +: WIDTH] & lanes[LSB +: WIDTH];
        else want <= 0;
    always @(*) if (i_past_ok) a_w1s_pulse_after_write: assert(i_port == want);
    always @(*) if (i_past_ok && i_rd_show && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_w1s_reads_zero: assert(i_rdata[LSB +: WIDTH] == 0);
endmodule

// w1c event: a hardware set is never lost (the flag is 1 in the clock after any set, whatever
// was written in the clock of the set); a write of 1 (or a hardware clear) with no set in
// the same clock clears it; nothing else changes it; a read returns the flag of the clock
// its address was taken.
module axil_field_w1c #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter integer LSB = 0,
    parameter integer WIDTH = 1,
    parameter [0:0] HW_CLEAR = 1'b0
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_wr_issue,
    input wire [AW-1:0]    i_wr_addr,
    input wire [31:0]      i_wr_data,
    input wire [3:0]       i_wr_strb,
    input wire             i_ar_hs,
    input wire             i_rd_show,
    input wire [AW-1:0]    i_rd_addr,
    input wire [31:0]      i_rdata,
    input wire             i_past_ok,
    input wire [WIDTH-1:0] i_port,
    input wire [WIDTH-1:0] i_set,
    input wire [WIDTH-1:0] i_clr
);
    wire [31:0] lanes = {{8{i_wr_strb[3]}}, {8{i_wr_strb[2]}}, {8{i_wr_strb[1]}}, {8{i_wr_strb[0]}}};
    wire [WIDTH-1:0] sw_clear = (i_wr_issue && i_wr_addr[AW-1:2] == ADDR[AW-1:2])
                                ? i_wr_data[LSB +: WIDTH] & lanes[LSB +: WIDTH] : 0;
    wire [WIDTH-1:0] clear = sw_clear | (HW_CLEAR ? i_clr : {WIDTH{1'b0}});
    reg [WIDTH-1:0] past_set, past_clear, past_flag, flag_read;
    always @(posedge i_clk) begin
        past_set <= i_set;
        past_clear <= clear;
        past_flag <= i_port;
    end
    always @(*) if (i_past_ok) begin
        a_event_set_never_lost: assert((i_port & past_set) == past_set);
        a_event_w1c_clears: assert((i_port & past_clear & ~past_set) == 0);
        a_event_holds: assert((i_port & ~past_set & ~past_clear) == (past_flag & ~past_set & ~past_clear));
    end
    // the value a read returns: the flag of the clock its address was taken
    always @(posedge i_clk) if (i_ar_hs) flag_read <= i_port;
    always @(*) if (i_past_ok && i_rd_show && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_event_reads_flag: assert(i_rdata[LSB +: WIDTH] == flag_read);
endmodule

// irq is the OR of the enabled events (computed by the harness from the field ports, each
// of which its own field model checks).
module axil_irq_model (
    input wire i_past_ok,
    input wire i_irq,
    input wire i_want
);
    always @(*) if (i_past_ok) a_irq_is_enabled_events: assert(i_irq == i_want);
endmodule

// Bits of a mapped word that no field covers read 0.
module axil_reserved_zero #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter [31:0] MASK = 0
) (
    input wire          i_rd_show,
    input wire [AW-1:0] i_rd_addr,
    input wire [31:0]   i_rdata,
    input wire          i_past_ok
);
    always @(*) if (i_past_ok && i_rd_show && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
        a_reserved_bits_read_zero: assert((i_rdata & MASK) == 0);
endmodule
// An IN_* word (rw bits MASK, WSTRB honoured) that feeds the core: the core's input, whenever
// offered (i_core_valid), is the word as it was when the START that began this inference
// was written, whatever was written to the word since. A START write is acted on unless an
// inference runs (from an acted-on START write to the core's result; hw/axil.py ignores a
// START written while BUSY or in the clock BUSY rises).
module axil_input_latch #(
    parameter integer AW = 12,
    parameter [AW-1:0] ADDR = 0,
    parameter integer WIDTH = 8,
    parameter [31:0] MASK = 32'hFFFF_FFFF,
    parameter [AW-1:0] CTRL_ADDR = 0,
    parameter integer START_BIT = 0
) (
    input wire             i_clk,
    input wire             i_aresetn,
    input wire             i_wr_issue,
    input wire [AW-1:0]    i_wr_addr,
    input wire [31:0]      i_wr_data,
    input wire [3:0]       i_wr_strb,
    input wire             i_result,
    input wire             i_core_valid,
    input wire [WIDTH-1:0] i_core_in,
    input wire             i_past_ok,
    output wire [31:0]     o_shadow,   // the word as written
    output wire [31:0]     o_snap,     // the word at the START of the running inference
    output wire            o_running   // an inference runs
);
    wire [31:0] bytes = {{8{i_wr_strb[3]}}, {8{i_wr_strb[2]}}, {8{i_wr_strb[1]}}, {8{i_wr_strb[0]}}};
    wire to_word = i_wr_issue && i_wr_addr[AW-1:2] == ADDR[AW-1:2];
    wire start = i_wr_issue && i_wr_addr[AW-1:2] == CTRL_ADDR[AW-1:2]
                 && i_wr_strb[START_BIT / 8] && i_wr_data[START_BIT];
    reg [31:0] shadow, snap;
    reg running;
    initial {shadow, running} = 33'h0;
    assign {o_shadow, o_snap, o_running} = {shadow, snap, running};
    always @(posedge i_clk)
        if (!i_aresetn) {shadow, running} <= 33'h0;
        else begin
            if (to_word) shadow <= ((shadow & ~bytes) | (i_wr_data & bytes)) & MASK;
            if (start && !running) begin
                running <= 1'b1;
                snap <= shadow;
            end else if (i_result) running <= 1'b0;
        end
    always @(*) if (i_past_ok && i_core_valid)
        a_core_input_latched_at_start: assert(i_core_in == snap[WIDTH-1:0]);
    always @(*) if (i_past_ok) c_written_while_running: cover(to_word && running);
endmodule


// ---- white-box invariants of a one-at-a-time bus top (octofuzz.hw.axil.AxiLiteStreamTop), which
// make the bus-level models above inductive: they tie each model's state to the registers of
// the register file and the glue it mirrors (probes of the design, f_probe_*).

// A model's register equals the design's register it mirrors, wherever i_when holds.
module model_is_rtl #(
    parameter integer WIDTH = 1
) (
    input wire             i_when,
    input wire [WIDTH-1:0] i_model,
    input wire [WIDTH-1:0] i_rtl
);
    always @(*) if (i_when) a_model_is_rtl: assert(i_model == i_rtl);
endmodule

// The glue and the core stub: an accepted input is in exactly one place (offered to the core,
// or in flight in it) while BUSY, and nowhere otherwise; the START pulse of the register file
// comes only in the clock after a write (its response is on the bus).
module axil_glue_invariant (
    input wire       i_aresetn,
    input wire       i_busy,
    input wire       i_pending,
    input wire [3:0] i_inflight,
    input wire       i_start_pulse,
    input wire       i_bvalid
);
    always @(*) begin
        a_busy_is_input_offered_or_in_core: assert(i_busy == (i_pending || i_inflight != 0));
        a_input_offered_or_in_core_not_both: assert(!(i_pending && i_inflight != 0));
        if (i_aresetn && i_start_pulse) a_start_pulse_after_write: assert(i_bvalid);
    end
endmodule

// DONE: a pending result (axil_done_model) is a set flag, a clear since the last result a
// clear flag, the modelled IRQ_EN the register's bit; and a START pulse while a result is
// pending is one written in the clock of that result (BUSY was 1 then: it is ignored).
module axil_done_invariant (
    input wire i_pending,
    input wire i_cleared,
    input wire i_irq_en,
    input wire i_flag,
    input wire i_irq_en_rtl,
    input wire i_start_pulse,
    input wire i_busy_at_write
);
    always @(*) begin
        if (i_pending) a_pending_result_flag_set: assert(i_flag);
        if (i_cleared) a_cleared_flag_clear: assert(!i_flag);
        a_irq_en_is_rtl: assert(i_irq_en == i_irq_en_rtl);
        if (i_pending && i_start_pulse) a_start_behind_result_ignored: assert(i_busy_at_write);
    end
endmodule

// An IN_* word (axil_input_latch): the modelled word is the register file's; an inference runs
// in the model exactly while the glue is BUSY or accepting a START; while BUSY the glue's
// latched word is the model's snapshot, and while accepting the word is still the snapshot
// (the START write was the last write).
module axil_latch_invariant #(
    parameter integer WIDTH = 8,
    parameter [31:0] MASK = 32'hFFFF_FFFF
) (
    input wire             i_running,
    input wire [31:0]      i_shadow,
    input wire [31:0]      i_snap,
    input wire             i_busy,
    input wire             i_start,
    input wire [WIDTH-1:0] i_word,
    input wire [WIDTH-1:0] i_latched
);
    always @(*) begin
        a_latch_word_is_rtl: assert(i_shadow[WIDTH-1:0] == i_word);
        a_latch_running_is_busy_or_start: assert(i_running == (i_busy || i_start));
        if (i_running && i_busy) a_latched_is_snap: assert(i_latched == i_snap[WIDTH-1:0]);
        if (i_start) a_snap_is_word_at_start: assert((i_snap & MASK) == (i_shadow & MASK));
    end
endmodule

`default_nettype wire
