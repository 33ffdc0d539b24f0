// SPDX-License-Identifier: MIT
// Register model of an AXI4-Lite register file, seen from the bus (and from the core side
// for results): one watcher tracks the current write and read, and one small module per
// register checks what a read returns. Needs a master that keeps at most one write and one
// read in flight (axil_slave_props with F_OPT_ONE_AT_A_TIME). Addresses decode by WORD
// (addr[AW-1:2]): every byte address of a word is the word.
//
// A read is "clean" when no write was between request and response from the clock its
// address was taken to the clock its data was taken, and "quiet" when no core result
// arrived in that window; a register whose value may legally change in the window is
// checked only on clean (and quiet) reads. A write is "issued" in the clock that completes
// its second handshake (AW or W); models update at the end of that clock.
`default_nettype none

module axil_watch #(
    parameter integer AW = 12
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
    output wire         o_rd_take,     // read data taken in this clock (R handshake)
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

    // ---- the write in flight
    reg aw_have, w_have, wr_done;
    reg [AW-1:0] aw_q;
    reg [31:0] w_q;
    reg [3:0] s_q;
    initial {aw_have, w_have, wr_done} = 3'b000;
    always @(posedge i_clk)
        if (!i_aresetn || b_hs) {aw_have, w_have, wr_done} <= 3'b000;
        else begin
            if (aw_hs) begin aw_have <= 1'b1; aw_q <= i_awaddr; end
            if (w_hs) begin w_have <= 1'b1; w_q <= i_wdata; s_q <= i_wstrb; end
            if (o_wr_issue) wr_done <= 1'b1;
        end
    assign o_wr_issue = !wr_done && (aw_hs || aw_have) && (w_hs || w_have);
    assign o_wr_addr = aw_hs ? i_awaddr : aw_q;
    assign o_wr_data = w_hs ? i_wdata : w_q;
    assign o_wr_strb = w_hs ? i_wstrb : s_q;
    assign o_wr_active = aw_have || w_have || aw_hs || w_hs;

    // ---- the read in flight
    reg rd_have, clean_q, quiet_q;
    reg [AW-1:0] ar_q;
    initial rd_have = 1'b0;
    always @(posedge i_clk)
        if (!i_aresetn || r_hs) rd_have <= 1'b0;
        else if (ar_hs) begin
            rd_have <= 1'b1;
            ar_q <= i_araddr;
            clean_q <= !o_wr_active;
            quiet_q <= !i_result;
        end else begin
            if (o_wr_active) clean_q <= 1'b0;
            if (i_result) quiet_q <= 1'b0;
        end
    assign o_rd_take = r_hs && rd_have;
    assign o_rd_addr = ar_q;
    assign o_rd_clean = clean_q && !o_wr_active;
    assign o_rd_quiet = quiet_q && !i_result;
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
    input wire          i_rd_take,
    input wire [AW-1:0] i_rd_addr,
    input wire          i_rd_clean,
    input wire [31:0]   i_rdata,
    input wire          i_past_ok
);
    wire [31:0] bytes = {{8{i_wr_strb[3]}}, {8{i_wr_strb[2]}}, {8{i_wr_strb[1]}}, {8{i_wr_strb[0]}}};
    reg [31:0] shadow;
    initial shadow = RESET;
    always @(posedge i_clk)
        if (!i_aresetn) shadow <= RESET;
        else if (i_wr_issue && i_wr_addr[AW-1:2] == ADDR[AW-1:2])
            shadow <= ((shadow & ~bytes) | (i_wr_data & bytes)) & MASK;
    always @(*) if (i_past_ok && i_rd_take && i_rd_clean && i_rd_addr[AW-1:2] == ADDR[AW-1:2]) begin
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
    input wire          i_rd_take,
    input wire [AW-1:0] i_rd_addr,
    input wire [31:0]   i_rdata,
    input wire          i_past_ok
);
    always @(*) if (i_past_ok && i_rd_take && i_rd_addr[AW-1:2] == ADDR[AW-1:2])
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
    input wire             i_rd_take,
    input wire [AW-1:0]    i_rd_addr,
    input wire             i_rd_quiet,
    input wire [31:0]      i_rdata,
    input wire             i_past_ok
);
    reg have;
    reg [WIDTH-1:0] shadow;
    initial have = 1'b0;
    always @(posedge i_clk)
        if (!i_aresetn) have <= 1'b0;
        else if (i_result) begin have <= 1'b1; shadow <= i_value; end
    wire [31:0] want = SIGNED ? {{(32 - WIDTH){shadow[WIDTH-1]}}, shadow}
                              : {{(32 - WIDTH){1'b0}}, shadow};
    always @(*) if (i_past_ok && have && i_rd_take && i_rd_quiet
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
    input wire          i_rd_take,
    input wire [AW-1:0] i_rd_addr,
    input wire          i_rd_clean,
    input wire          i_rd_quiet,
    input wire [31:0]   i_rdata,
    input wire          i_irq,
    input wire          i_past_ok
);
    wire to_status = i_wr_issue && i_wr_addr[AW-1:2] == STATUS_ADDR[AW-1:2];
    wire to_ctrl = i_wr_issue && i_wr_addr[AW-1:2] == CTRL_ADDR[AW-1:2];
    wire clear = to_status && i_wr_strb[DONE_BIT / 8] && i_wr_data[DONE_BIT];
    wire start = to_ctrl && i_wr_strb[START_BIT / 8] && i_wr_data[START_BIT];
    reg pending;   // a result arrived and no clear (or START) was issued after it
    reg cleared;   // a clear was issued and no result arrived since
    reg irq_en;
    initial {pending, cleared, irq_en} = 3'b000;
    always @(posedge i_clk)
        if (!i_aresetn) {pending, cleared, irq_en} <= 3'b000;
        else begin
            if (i_result) pending <= 1'b1;
            else if (clear || start) pending <= 1'b0;
            if (i_result) cleared <= 1'b0;
            else if (clear) cleared <= 1'b1;
            if (to_ctrl && i_wr_strb[IRQ_EN_BIT / 8]) irq_en <= i_wr_data[IRQ_EN_BIT];
        end
    wire status_read = i_past_ok && i_rd_take && i_rd_clean && i_rd_quiet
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
    input wire          i_rd_take,
    input wire [AW-1:0] i_rd_addr,
    input wire [31:0]   i_rdata,
    input wire [1:0]    i_rresp,
    input wire          i_past_ok
);
    reg [AW-1:0] wa;
    always @(posedge i_clk) if (i_wr_issue) wa <= i_wr_addr;
    wire w_mapped = MAPPED[wa[AW-1:2]];
    wire r_mapped = MAPPED[i_rd_addr[AW-1:2]];
    always @(*) if (i_past_ok && i_bvalid && i_bready)
        a_bresp_as_documented: assert(i_bresp == (w_mapped ? 2'b00 : UNMAPPED_RESP));
    always @(*) if (i_past_ok && i_rd_take) begin
        a_rresp_as_documented: assert(i_rresp == (r_mapped ? 2'b00 : UNMAPPED_RESP));
        if (!r_mapped && UNMAPPED_RESP == 2'b00) a_unmapped_reads_zero: assert(i_rdata == 0);
    end
endmodule
`default_nettype wire
