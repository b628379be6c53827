	.text
	.file	"kernel"
	.globl	base_c82_0_kernel_0_serial
	.p2align	4, 0x90
	.type	base_c82_0_kernel_0_serial,@function
base_c82_0_kernel_0_serial:
	movq	(%rdi), %rax
	movq	8(%rdi), %rcx
	movl	4(%rax), %eax
	movq	32872(%rcx), %rcx
	movl	%eax, (%rcx)
	retq
.Lfunc_end0:
	.size	base_c82_0_kernel_0_serial, .Lfunc_end0-base_c82_0_kernel_0_serial

	.section	.rodata.cst16,"aM",@progbits,16
	.p2align	4
.LCPI1_0:
	.long	0
	.long	1
	.long	1
	.long	1
	.text
	.globl	base_c82_0_kernel_1_range_for
	.p2align	4, 0x90
	.type	base_c82_0_kernel_1_range_for,@function
base_c82_0_kernel_1_range_for:
	subq	$56, %rsp
	movq	%rdi, (%rsp)
	movq	$0, 8(%rsp)
	movq	$1, 32(%rsp)
	leaq	function_body(%rip), %rax
	movq	%rax, 16(%rsp)
	movq	$0, 24(%rsp)
	vmovaps	.LCPI1_0(%rip), %xmm0
	vmovups	%xmm0, 40(%rsp)
	movq	8(%rdi), %rax
	movq	8280(%rax), %rdi
	leaq	cpu_parallel_range_for_task(%rip), %r8
	movq	%rsp, %rcx
	movl	$1, %esi
	movl	$1, %edx
	callq	*8288(%rax)
	addq	$56, %rsp
	retq
.Lfunc_end1:
	.size	base_c82_0_kernel_1_range_for, .Lfunc_end1-base_c82_0_kernel_1_range_for

	.section	.rodata.cst8,"aM",@progbits,8
	.p2align	3
.LCPI2_0:
	.quad	0x8000000000000000
.LCPI2_1:
	.quad	0x01a56e1fc2f8f359
	.text
	.p2align	4, 0x90
	.type	function_body,@function
function_body:
	pushq	%rbp
	pushq	%r15
	pushq	%r14
	pushq	%r13
	pushq	%r12
	pushq	%rbx
	pushq	%rax
	movq	%rdi, -128(%rsp)
	movq	8(%rdi), %rax
	movq	32872(%rax), %rax
	movl	(%rax), %ecx
	cmpl	$513, %ecx
	movl	$512, %eax
	cmovgel	%ecx, %eax
	imull	%eax, %edx
	addl	%edx, %eax
	cmpl	%eax, %ecx
	cmovll	%ecx, %eax
	cmpl	%eax, %edx
	jge	.LBB2_17
	movq	-128(%rsp), %rcx
	movq	(%rcx), %rcx
	movq	%rcx, -120(%rsp)
	movslq	%edx, %rdi
	cltq
	movq	%rax, -112(%rsp)
	vmovddup	.LCPI2_0(%rip), %xmm25
	vmovddup	.LCPI2_1(%rip), %xmm26
	vmovapd	%xmm25, -80(%rsp)
	vmovapd	%xmm26, -96(%rsp)
	jmp	.LBB2_2
	.p2align	4, 0x90
.LBB2_3:
	vxorpd	%xmm12, %xmm12, %xmm12
	vxorpd	%xmm13, %xmm13, %xmm13
	vxorpd	%xmm11, %xmm11, %xmm11
.LBB2_16:
	movq	-120(%rsp), %rdx
	movq	88(%rdx), %rax
	movq	-104(%rsp), %rdi
	vmovsd	%xmm12, (%rax,%rdi,8)
	movq	88(%rdx), %rax
	movl	84(%rdx), %ecx
	addl	%edi, %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm13, (%rax,%rcx,8)
	movq	88(%rdx), %rax
	movl	84(%rdx), %ecx
	leal	(%rdi,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	%xmm11, (%rax,%rcx,8)
	incq	%rdi
	cmpq	-112(%rsp), %rdi
	je	.LBB2_17
.LBB2_2:
	movq	-128(%rsp), %rax
	movq	(%rax), %rax
	movl	20(%rax), %r13d
	testl	%r13d, %r13d
	movq	%rdi, -104(%rsp)
	jle	.LBB2_3
	movq	-120(%rsp), %rsi
	movq	8(%rsi), %rax
	movl	4(%rsi), %ecx
	vmovsd	(%rax,%rdi,8), %xmm9
	leal	(%rcx,%rdi), %edx
	movslq	%edx, %rdx
	vmovsd	(%rax,%rdx,8), %xmm0
	leal	(%rdi,%rcx,2), %ecx
	movslq	%ecx, %rcx
	vmovsd	(%rax,%rcx,8), %xmm10
	vxorpd	%xmm25, %xmm0, %xmm1
	movq	56(%rsi), %rbx
	movq	72(%rsi), %rax
	movq	24(%rsi), %r9
	movl	20(%rsi), %r12d
	leal	(%r12,%r12), %r11d
	movq	40(%rsi), %rcx
	movl	36(%rsi), %r10d
	leal	(%r10,%r10), %r14d
	vxorpd	%xmm11, %xmm11, %xmm11
	cmpl	$4, %r13d
	jb	.LBB2_5
	leaq	-1(%r13), %rsi
	leal	(%r14,%rsi), %edi
	cmpl	%r14d, %edi
	jl	.LBB2_5
	leal	(%r10,%rsi), %edi
	cmpl	%r10d, %edi
	jl	.LBB2_5
	leal	(%r12,%rsi), %edi
	cmpl	%r12d, %edi
	jl	.LBB2_5
	leal	(%r11,%rsi), %edi
	cmpl	%r11d, %edi
	jl	.LBB2_5
	shrq	$32, %rsi
	movl	$0, %edx
	vxorpd	%xmm13, %xmm13, %xmm13
	vxorpd	%xmm12, %xmm12, %xmm12
	jne	.LBB2_14
	movl	%r13d, %edx
	andl	$-4, %edx
	vbroadcastsd	%xmm9, %ymm2
	vmovupd	%ymm2, -32(%rsp)
	vmovapd	%xmm0, -48(%rsp)
	vbroadcastsd	%xmm0, %ymm7
	vbroadcastsd	%xmm10, %ymm2
	vmovapd	%xmm1, -64(%rsp)
	vbroadcastsd	%xmm1, %ymm3
	movl	%r11d, %ebp
	movl	%r14d, %r8d
	vxorpd	%xmm6, %xmm6, %xmm6
	xorl	%r15d, %r15d
	vxorpd	%xmm11, %xmm11, %xmm11
	vxorpd	%xmm12, %xmm12, %xmm12
	.p2align	4, 0x90
.LBB2_12:
	vmovupd	(%rbx,%r15,8), %ymm13
	vmovupd	(%rax,%r15,8), %ymm14
	vmovupd	(%r9,%r15,8), %ymm22
	leal	(%r12,%r15), %esi
	movslq	%esi, %rsi
	vmovupd	(%r9,%rsi,8), %ymm18
	leal	(%rbp,%r15), %esi
	movslq	%esi, %rsi
	vmovupd	(%rcx,%r15,8), %ymm24
	vmovupd	(%r9,%rsi,8), %ymm28
	leal	(%r10,%r15), %esi
	movslq	%esi, %rsi
	leal	(%r8,%r15), %edi
	movslq	%edi, %rdi
	vmovupd	(%rcx,%rsi,8), %ymm1
	vmovupd	(%rcx,%rdi,8), %ymm29
	vmovupd	-32(%rsp), %ymm0
	vsubpd	%ymm22, %ymm0, %ymm26
	vsubpd	%ymm18, %ymm7, %ymm4
	vsubpd	%ymm24, %ymm0, %ymm25
	vsubpd	%ymm28, %ymm2, %ymm20
	vsubpd	%ymm1, %ymm7, %ymm0
	vsubpd	%ymm29, %ymm2, %ymm21
	vmulpd	%ymm20, %ymm0, %ymm15
	vfmsub231pd	%ymm4, %ymm21, %ymm15
	vmulpd	%ymm26, %ymm21, %ymm17
	vfmsub231pd	%ymm20, %ymm25, %ymm17
	vmulpd	%ymm4, %ymm25, %ymm16
	vsubpd	%ymm22, %ymm24, %ymm30
	vsubpd	%ymm18, %ymm1, %ymm24
	vsubpd	%ymm28, %ymm29, %ymm28
	vmulpd	%ymm30, %ymm30, %ymm22
	vfmsub231pd	%ymm26, %ymm0, %ymm16
	vfmadd231pd	%ymm24, %ymm24, %ymm22
	vfmadd231pd	%ymm28, %ymm28, %ymm22
	vmulpd	%ymm20, %ymm20, %ymm29
	vmulpd	%ymm26, %ymm30, %ymm31
	vsubpd	%ymm18, %ymm3, %ymm18
	vmulpd	%ymm17, %ymm17, %ymm8
	vsubpd	%ymm1, %ymm3, %ymm1
	vmulpd	%ymm18, %ymm25, %ymm5
	vfmsub231pd	%ymm26, %ymm1, %ymm5
	vfmadd213pd	%ymm14, %ymm26, %ymm26
	vmovapd	%ymm4, %ymm19
	vfmadd213pd	%ymm26, %ymm4, %ymm19
	vaddpd	%ymm29, %ymm19, %ymm19
	vmulpd	%ymm21, %ymm21, %ymm27
	vmulpd	%ymm25, %ymm30, %ymm30
	vfmadd213pd	%ymm14, %ymm25, %ymm25
	vmovapd	%ymm0, %ymm23
	vfmadd213pd	%ymm25, %ymm0, %ymm23
	vaddpd	%ymm27, %ymm23, %ymm23
	vsqrtpd	%ymm19, %ymm19
	vsqrtpd	%ymm23, %ymm23
	vfmadd231pd	%ymm20, %ymm28, %ymm31
	vfmadd213pd	%ymm31, %ymm24, %ymm4
	vfmadd231pd	%ymm28, %ymm21, %ymm30
	vfmadd213pd	%ymm30, %ymm24, %ymm0
	vmulpd	%ymm19, %ymm0, %ymm0
	vmulpd	%ymm19, %ymm23, %ymm19
	vfmadd213pd	%ymm8, %ymm14, %ymm22
	vmovapd	%ymm16, %ymm8
	vfmadd213pd	%ymm22, %ymm16, %ymm8
	vbroadcastsd	.LCPI2_1(%rip), %ymm14
	vfmsub231pd	%ymm4, %ymm23, %ymm0
	vfmadd231pd	%ymm15, %ymm15, %ymm8
	vmulpd	%ymm20, %ymm1, %ymm4
	vfmsub231pd	%ymm21, %ymm18, %ymm4
	vfmadd231pd	%ymm18, %ymm18, %ymm26
	vaddpd	%ymm29, %ymm26, %ymm20
	vfmadd213pd	%ymm14, %ymm19, %ymm8
	vsqrtpd	%ymm20, %ymm19
	vfmadd231pd	%ymm1, %ymm1, %ymm25
	vaddpd	%ymm27, %ymm25, %ymm20
	vsqrtpd	%ymm20, %ymm20
	vfmadd231pd	%ymm18, %ymm24, %ymm31
	vmulpd	%ymm0, %ymm13, %ymm0
	vfmadd231pd	%ymm1, %ymm24, %ymm30
	vmulpd	%ymm19, %ymm30, %ymm1
	vfmsub231pd	%ymm31, %ymm20, %ymm1
	vmulpd	%ymm1, %ymm13, %ymm1
	vmulpd	%ymm19, %ymm20, %ymm13
	vdivpd	%ymm8, %ymm0, %ymm0
	vfmadd231pd	%ymm5, %ymm5, %ymm22
	vfmadd231pd	%ymm4, %ymm4, %ymm22
	vfmadd213pd	%ymm14, %ymm13, %ymm22
	vdivpd	%ymm22, %ymm1, %ymm1
	vsubpd	%ymm1, %ymm0, %ymm8
	vfmadd231pd	%ymm4, %ymm1, %ymm12
	vfmadd231pd	%ymm15, %ymm0, %ymm12
	vfmadd231pd	%ymm8, %ymm17, %ymm11
	vfmadd231pd	%ymm5, %ymm1, %ymm6
	vfmadd231pd	%ymm16, %ymm0, %ymm6
	addq	$4, %r15
	cmpq	%r15, %rdx
	jne	.LBB2_12
	vextractf128	$1, %ymm12, %xmm0
	vaddpd	%xmm0, %xmm12, %xmm0
	vpermilpd	$1, %xmm0, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm12
	vextractf128	$1, %ymm11, %xmm1
	vaddpd	%xmm1, %xmm11, %xmm1
	vpermilpd	$1, %xmm1, %xmm4
	vaddsd	%xmm4, %xmm1, %xmm13
	vextractf128	$1, %ymm6, %xmm1
	vaddpd	%xmm1, %xmm6, %xmm1
	vpermilpd	$1, %xmm1, %xmm4
	vaddsd	%xmm4, %xmm1, %xmm11
	cmpq	%r13, %rdx
	vmovapd	-80(%rsp), %xmm25
	vmovapd	-96(%rsp), %xmm26
	vmovapd	-48(%rsp), %xmm0
	vmovapd	-64(%rsp), %xmm1
	je	.LBB2_16
	jmp	.LBB2_14
	.p2align	4, 0x90
.LBB2_5:
	xorl	%edx, %edx
	vxorpd	%xmm13, %xmm13, %xmm13
	vxorpd	%xmm12, %xmm12, %xmm12
.LBB2_14:
	vunpcklpd	%xmm0, %xmm1, %xmm8
	addl	%edx, %r14d
	addl	%edx, %r10d
	addl	%edx, %r11d
	addl	%edx, %r12d
	leaq	(%rcx,%rdx,8), %r8
	leaq	(%r9,%rdx,8), %r15
	leaq	(%rax,%rdx,8), %rsi
	leaq	(%rbx,%rdx,8), %rax
	subq	%rdx, %r13
	xorl	%ebx, %ebx
	.p2align	4, 0x90
.LBB2_15:
	vmovsd	(%rsi,%rbx,8), %xmm14
	vmovsd	(%r15,%rbx,8), %xmm2
	leal	(%r12,%rbx), %ebp
	movslq	%ebp, %rbp
	leal	(%r11,%rbx), %edi
	movslq	%edi, %rdi
	vmovsd	(%r9,%rdi,8), %xmm3
	vmovsd	(%r8,%rbx,8), %xmm4
	leal	(%r10,%rbx), %edi
	movslq	%edi, %rdi
	leal	(%r14,%rbx), %edx
	movslq	%edx, %rdx
	vmovsd	(%rcx,%rdx,8), %xmm6
	vsubsd	%xmm2, %xmm9, %xmm0
	vsubsd	%xmm3, %xmm10, %xmm24
	vsubsd	%xmm4, %xmm9, %xmm1
	vsubsd	%xmm6, %xmm10, %xmm23
	vmulsd	%xmm0, %xmm23, %xmm15
	vfmsub231sd	%xmm24, %xmm1, %xmm15
	vmulsd	%xmm15, %xmm15, %xmm16
	vsubsd	%xmm2, %xmm4, %xmm2
	vmovddup	(%r9,%rbp,8), %xmm17
	vmovddup	(%rcx,%rdi,8), %xmm19
	vsubsd	%xmm17, %xmm19, %xmm18
	vsubsd	%xmm3, %xmm6, %xmm3
	vmulsd	%xmm2, %xmm2, %xmm6
	vfmadd231sd	%xmm18, %xmm18, %xmm6
	vfmadd231sd	%xmm3, %xmm3, %xmm6
	vmulsd	%xmm0, %xmm2, %xmm22
	vmovddup	%xmm0, %xmm20
	vfmadd213sd	%xmm14, %xmm0, %xmm0
	vmulsd	%xmm1, %xmm2, %xmm2
	vmovddup	%xmm1, %xmm21
	vfmadd213sd	%xmm14, %xmm1, %xmm1
	vfmadd231sd	%xmm24, %xmm3, %xmm22
	vfmadd231sd	%xmm3, %xmm23, %xmm2
	vfmadd213sd	%xmm16, %xmm14, %xmm6
	vsubpd	%xmm17, %xmm8, %xmm3
	vsubpd	%xmm19, %xmm8, %xmm4
	vmovddup	%xmm23, %xmm5
	vmovddup	%xmm24, %xmm7
	vmulpd	%xmm7, %xmm4, %xmm7
	vfmsub231pd	%xmm5, %xmm3, %xmm7
	vmulpd	%xmm3, %xmm21, %xmm5
	vfmsub231pd	%xmm20, %xmm4, %xmm5
	vfmadd231sd	%xmm24, %xmm24, %xmm0
	vmovddup	%xmm0, %xmm0
	vfmadd231pd	%xmm3, %xmm3, %xmm0
	vsqrtpd	%xmm0, %xmm14
	vfmadd231sd	%xmm23, %xmm23, %xmm1
	vmovddup	%xmm1, %xmm1
	vfmadd231pd	%xmm4, %xmm4, %xmm1
	vsqrtpd	%xmm1, %xmm16
	vmovddup	%xmm18, %xmm0
	vmovddup	%xmm22, %xmm1
	vfmadd231pd	%xmm3, %xmm0, %xmm1
	vmovddup	%xmm2, %xmm2
	vfmadd231pd	%xmm4, %xmm0, %xmm2
	vmulpd	%xmm2, %xmm14, %xmm0
	vfmsub231pd	%xmm1, %xmm16, %xmm0
	vmulpd	(%rax,%rbx,8){1to2}, %xmm0, %xmm0
	vmulpd	%xmm14, %xmm16, %xmm1
	vmovddup	%xmm6, %xmm2
	vfmadd231pd	%xmm5, %xmm5, %xmm2
	vfmadd231pd	%xmm7, %xmm7, %xmm2
	vfmadd213pd	%xmm26, %xmm1, %xmm2
	vdivpd	%xmm2, %xmm0, %xmm0
	vmulpd	%xmm7, %xmm0, %xmm1
	vmulpd	%xmm5, %xmm0, %xmm2
	vpermilpd	$1, %xmm0, %xmm3
	vsubsd	%xmm0, %xmm3, %xmm0
	vaddsd	%xmm1, %xmm12, %xmm3
	vpermilpd	$1, %xmm1, %xmm1
	vaddsd	%xmm1, %xmm3, %xmm12
	vfmadd231sd	%xmm0, %xmm15, %xmm13
	vaddsd	%xmm2, %xmm11, %xmm0
	vpermilpd	$1, %xmm2, %xmm1
	vaddsd	%xmm1, %xmm0, %xmm11
	incq	%rbx
	cmpq	%rbx, %r13
	jne	.LBB2_15
	jmp	.LBB2_16
.LBB2_17:
	addq	$8, %rsp
	popq	%rbx
	popq	%r12
	popq	%r13
	popq	%r14
	popq	%r15
	popq	%rbp
	vzeroupper
	retq
.Lfunc_end2:
	.size	function_body, .Lfunc_end2-function_body

	.p2align	4, 0x90
	.type	cpu_parallel_range_for_task,@function
cpu_parallel_range_for_task:
	.cfi_startproc
	pushq	%rbp
	.cfi_def_cfa_offset 16
	.cfi_offset %rbp, -16
	movq	%rsp, %rbp
	.cfi_def_cfa_register %rbp
	pushq	%r15
	pushq	%r14
	pushq	%r13
	pushq	%r12
	pushq	%rbx
	subq	$72, %rsp
	.cfi_offset %rbx, -56
	.cfi_offset %r12, -48
	.cfi_offset %r13, -40
	.cfi_offset %r14, -32
	.cfi_offset %r15, -24
	movl	%edx, %r12d
	movl	%esi, %eax
	movq	(%rdi), %rdx
	movq	8(%rdi), %r8
	movq	16(%rdi), %r14
	movq	24(%rdi), %rcx
	movq	%rcx, -72(%rbp)
	movq	32(%rdi), %rcx
	movl	40(%rdi), %esi
	movl	44(%rdi), %ebx
	movl	48(%rdi), %r13d
	movl	52(%rdi), %edi
	movq	%rsp, %r15
	addq	$15, %rcx
	andq	$-16, %rcx
	subq	%rcx, %r15
	movq	%r15, %rsp
	testq	%r8, %r8
	movq	%rdx, -64(%rbp)
	je	.LBB3_2
	movl	%edi, -44(%rbp)
	movq	%rdx, %rdi
	movl	%esi, -52(%rbp)
	movq	%r15, %rsi
	movl	%eax, -48(%rbp)
	callq	*%r8
	movl	-44(%rbp), %edi
	movl	-48(%rbp), %eax
	movl	-52(%rbp), %esi
	movq	-64(%rbp), %rdx
.LBB3_2:
	movups	(%rdx), %xmm0
	movups	16(%rdx), %xmm1
	movaps	%xmm1, -96(%rbp)
	movaps	%xmm0, -112(%rbp)
	movl	%eax, -96(%rbp)
	cmpl	$-1, %edi
	je	.LBB3_7
	cmpl	$1, %edi
	jne	.LBB3_10
	imull	%r13d, %r12d
	addl	%esi, %r12d
	addl	%r12d, %r13d
	cmpl	%r13d, %ebx
	cmovll	%ebx, %r13d
	cmpl	%r13d, %r12d
	jge	.LBB3_10
	leaq	-112(%rbp), %rbx
	.p2align	4, 0x90
.LBB3_6:
	movq	%rbx, %rdi
	movq	%r15, %rsi
	movl	%r12d, %edx
	callq	*%r14
	incl	%r12d
	cmpl	%r13d, %r12d
	jl	.LBB3_6
	jmp	.LBB3_10
.LBB3_7:
	imull	%r13d, %r12d
	subl	%r12d, %ebx
	imull	%ebx, %r13d
	cmpl	%r13d, %esi
	cmovgl	%esi, %r13d
	cmpl	%r13d, %ebx
	jle	.LBB3_10
	leaq	-112(%rbp), %r12
	.p2align	4, 0x90
.LBB3_9:
	decl	%ebx
	movq	%r12, %rdi
	movq	%r15, %rsi
	movl	%ebx, %edx
	callq	*%r14
	cmpl	%r13d, %ebx
	jg	.LBB3_9
.LBB3_10:
	movq	-72(%rbp), %rax
	testq	%rax, %rax
	je	.LBB3_12
	movq	-64(%rbp), %rdi
	movq	%r15, %rsi
	callq	*%rax
.LBB3_12:
	leaq	-40(%rbp), %rsp
	popq	%rbx
	popq	%r12
	popq	%r13
	popq	%r14
	popq	%r15
	popq	%rbp
	.cfi_def_cfa %rsp, 8
	retq
.Lfunc_end3:
	.size	cpu_parallel_range_for_task, .Lfunc_end3-cpu_parallel_range_for_task
	.cfi_endproc

	.ident	"Ubuntu clang version 14.0.6"
	.section	".note.GNU-stack","",@progbits
