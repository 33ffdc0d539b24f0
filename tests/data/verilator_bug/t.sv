module t(s, y);
  input [2:0] s;
  output y;
  wire a;
  wire b;
  assign a = 4'h8 >> s;
  assign b = 5'h13 >> s;
  assign y = | { b, a };
endmodule
