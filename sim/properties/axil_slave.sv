// SPDX-License-Identifier: Apache-2.0
// axil_slave_props: AXI4-Lite slave protocol properties (master assumptions, slave
// assertions, covers) for SymbiYosys, read by `read_verilog -formal -sv`.
//
// Adapted from ZipCPU wb2axip bench/formal/faxil_slave.v (Copyright (C) 2018-2025
// Gisselquist Technology, LLC, Apache License 2.0), commit df8e7649: the reset rules, the
// valid/stable rules, the outstanding counters and "no response without a request". Changes
// here: fixed single-reset style (synchronous, active low), every property labelled so the
// runner can name it, an optional same-cycle reset check (BVALID/RVALID low in EVERY reset
// cycle, not only the one after), an explicit outstanding bound F_MAXOUT, and the covers of issue 14
// (back-to-back writes and reads, AW before W, W before AW, read during write).
`default_nettype none
module axil_slave_props #(
    parameter integer AW = 12,
    parameter integer DW = 32,
    // counters are F_LGDEPTH bits wide; outstanding transactions per channel <= F_MAXOUT
    parameter integer F_LGDEPTH = 4,
    parameter integer F_MAXOUT = 2,
    // 1: BVALID/RVALID must be low in every cycle ARESETn is low (not only the cycle after)
    parameter [0:0] F_OPT_RESET_COMB = 1'b0,
    // 1: a slave without a request queue: every accepted request shows its response from the
    // next clock on (outstanding count == response valid), which also closes k-induction
    parameter [0:0] F_OPT_RESP_NEXT_CLOCK = 1'b0
) (
    input wire          i_clk,
    input wire          i_aresetn,
    input wire [AW-1:0] i_awaddr,
    input wire          i_awvalid,
    input wire          i_awready,
    input wire [DW-1:0] i_wdata,
    input wire [DW/8-1:0] i_wstrb,
    input wire          i_wvalid,
    input wire          i_wready,
    input wire [1:0]    i_bresp,
    input wire          i_bvalid,
    input wire          i_bready,
    input wire [AW-1:0] i_araddr,
    input wire          i_arvalid,
    input wire          i_arready,
    input wire [DW-1:0] i_rdata,
    input wire [1:0]    i_rresp,
    input wire          i_rvalid,
    input wire          i_rready,
    output reg [F_LGDEPTH-1:0] f_awr_outstanding,
    output reg [F_LGDEPTH-1:0] f_wr_outstanding,
    output reg [F_LGDEPTH-1:0] f_rd_outstanding
);
    wire aw_hs = i_awvalid && i_awready && i_aresetn;
    wire w_hs  = i_wvalid && i_wready && i_aresetn;
    wire b_hs  = i_bvalid && i_bready && i_aresetn;
    wire ar_hs = i_arvalid && i_arready && i_aresetn;
    wire r_hs  = i_rvalid && i_rready && i_aresetn;

    reg f_past_valid;
    initial f_past_valid = 1'b0;
    always @(posedge i_clk) f_past_valid <= 1'b1;

    // ---- reset (faxil_slave "Reset properties"): start in reset, masters idle in reset
    always @(*) if (!f_past_valid) m_initial_reset: assume(!i_aresetn);
    always @(*) if (!i_aresetn) begin
        m_no_awvalid_in_reset: assume(!i_awvalid);
        m_no_wvalid_in_reset: assume(!i_wvalid);
        m_no_arvalid_in_reset: assume(!i_arvalid);
    end
    // (checked in the clock itself, with the reset of the clock before registered here)
    reg f_past_resetn;
    initial f_past_resetn = 1'b0;
    always @(posedge i_clk) f_past_resetn <= i_aresetn;
    always @(*) if (f_past_valid && !f_past_resetn) begin
        m_no_awvalid_after_reset: assume(!i_awvalid);
        m_no_wvalid_after_reset: assume(!i_wvalid);
        m_no_arvalid_after_reset: assume(!i_arvalid);
        a_no_bvalid_after_reset: assert(!i_bvalid);
        a_no_rvalid_after_reset: assert(!i_rvalid);
    end
    generate if (F_OPT_RESET_COMB) begin : g_reset_comb
        always @(*) if (!i_aresetn) begin
            a_no_bvalid_in_reset: assert(!i_bvalid);
            a_no_rvalid_in_reset: assert(!i_rvalid);
        end
    end endgenerate

    // ---- stability (faxil_slave "Stability properties")
    always @(posedge i_clk) if (f_past_valid && $past(i_aresetn) && i_aresetn) begin
        if ($past(i_awvalid && !i_awready)) begin
            m_awvalid_held: assume(i_awvalid);
            m_awaddr_stable: assume($stable(i_awaddr));
        end
        if ($past(i_wvalid && !i_wready)) begin
            m_wvalid_held: assume(i_wvalid);
            m_wdata_stable: assume($stable(i_wdata) && $stable(i_wstrb));
        end
        if ($past(i_arvalid && !i_arready)) begin
            m_arvalid_held: assume(i_arvalid);
            m_araddr_stable: assume($stable(i_araddr));
        end
        if ($past(i_bvalid && !i_bready)) begin
            a_bvalid_held: assert(i_bvalid);
            a_bresp_stable: assert($stable(i_bresp));
        end
        if ($past(i_rvalid && !i_rready)) begin
            a_rvalid_held: assert(i_rvalid);
            a_rdata_stable: assert($stable(i_rdata) && $stable(i_rresp));
        end
    end

    // ---- responses: no EXOKAY on AXI4-Lite
    always @(*) if (i_aresetn && i_bvalid) a_bresp_not_exokay: assert(i_bresp != 2'b01);
    always @(*) if (i_aresetn && i_rvalid) a_rresp_not_exokay: assert(i_rresp != 2'b01);

    // ---- outstanding counters (faxil_slave "Count outstanding transactions")
    initial f_awr_outstanding = 0;
    initial f_wr_outstanding = 0;
    initial f_rd_outstanding = 0;
    always @(posedge i_clk)
        if (!i_aresetn) f_awr_outstanding <= 0;
        else f_awr_outstanding <= f_awr_outstanding + aw_hs - b_hs;
    always @(posedge i_clk)
        if (!i_aresetn) f_wr_outstanding <= 0;
        else f_wr_outstanding <= f_wr_outstanding + w_hs - b_hs;
    always @(posedge i_clk)
        if (!i_aresetn) f_rd_outstanding <= 0;
        else f_rd_outstanding <= f_rd_outstanding + ar_hs - r_hs;

    // no response without a request (a request and its response cannot share a clock)
    always @(*) if (i_aresetn && i_bvalid) begin
        a_no_bvalid_without_aw: assert(f_awr_outstanding > 0);
        a_no_bvalid_without_w: assert(f_wr_outstanding > 0);
    end
    always @(*) if (i_aresetn && i_rvalid) a_no_rvalid_without_ar: assert(f_rd_outstanding > 0);

    // bounded outstanding count
    always @(*) begin
        a_aw_outstanding_bounded: assert(f_awr_outstanding <= F_MAXOUT);
        a_w_outstanding_bounded: assert(f_wr_outstanding <= F_MAXOUT);
        a_ar_outstanding_bounded: assert(f_rd_outstanding <= F_MAXOUT);
    end


    generate if (F_OPT_RESP_NEXT_CLOCK) begin : g_next
        always @(*) if (i_aresetn) begin
            a_write_answered_next_clock: assert(f_awr_outstanding == i_bvalid
                                                && f_wr_outstanding == i_bvalid);
            a_read_answered_next_clock: assert(f_rd_outstanding == i_rvalid);
        end
    end endgenerate

    // ---- covers (the master may present AW and W in any order; the slave may take them
    // in one clock): a write whose AWVALID waited alone before WVALID came, and the reverse
    reg f_b_last, f_r_last, f_aw_alone, f_w_alone;
    initial {f_b_last, f_r_last, f_aw_alone, f_w_alone} = 4'b0000;
    always @(posedge i_clk) begin
        f_b_last <= b_hs;
        f_r_last <= r_hs;
        if (!i_aresetn || b_hs) {f_aw_alone, f_w_alone} <= 2'b00;
        else begin
            if (i_awvalid && !i_wvalid && f_wr_outstanding == f_awr_outstanding) f_aw_alone <= 1'b1;
            if (i_wvalid && !i_awvalid && f_wr_outstanding == f_awr_outstanding) f_w_alone <= 1'b1;
        end
    end
    always @(*) if (i_aresetn) begin
        c_write: cover(b_hs && i_bresp == 2'b00);
        c_read: cover(r_hs && i_rresp == 2'b00);
        // write (read) responses taken in two consecutive clocks
        c_back_to_back_writes: cover(b_hs && f_b_last);
        c_back_to_back_reads: cover(r_hs && f_r_last);
        c_aw_before_w: cover(b_hs && f_aw_alone);
        c_w_before_aw: cover(b_hs && f_w_alone);
        // a read taken while a write is between its request and its response
        c_read_during_write: cover(ar_hs && (aw_hs || w_hs || f_awr_outstanding > 0
                                             || f_wr_outstanding > 0));
    end
endmodule
`default_nettype wire
